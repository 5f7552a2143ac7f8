"""Fuzz the scene reader (``Scenario.from_json``, then ``to_json`` and back) with atheris.

Run: ``python tests/fuzz/fuzz_scene.py -max_total_time=60 build/fuzz/scene tests/fuzz/corpus/scene``
(new inputs go to the first folder; ``make fuzz`` does this for every target).
"""

import sys

if __name__ == "__main__":  # run as a script, this folder is on sys.path
    from _harness import run

    run("scene", sys.argv)
