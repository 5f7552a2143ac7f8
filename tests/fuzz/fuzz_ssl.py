"""Fuzz the SSL packet decoders (vision, tracker, referee) and the log reader with atheris.

Run: ``python tests/fuzz/fuzz_ssl.py -max_total_time=60 build/fuzz/ssl tests/fuzz/corpus/ssl``
(new inputs go to the first folder; ``make fuzz`` does this for every target). Needs the ``ssl``
extra (protobuf) besides ``fuzz``.
"""

import sys

if __name__ == "__main__":  # run as a script, this folder is on sys.path
    import atheris

    with atheris.instrument_imports(include=["fuzzypass"]):  # the targets import these after the harness
        import fuzzypass.world.sources.ssl_decode
        import fuzzypass.world.sources.ssl_log  # noqa: F401

    from _harness import run

    run("ssl", sys.argv)
