"""Fuzz the FLL reader (``fuzzypass.fuzzy.fll.read``, then ``dumps`` and back, and its ``.fis`` text) with atheris.

Run: ``python tests/fuzz/fuzz_fll.py -max_total_time=60 build/fuzz/fll tests/fuzz/corpus/fll``
(new inputs go to the first folder; ``make fuzz`` does this for every target).
"""

import sys

if __name__ == "__main__":  # run as a script, this folder is on sys.path
    from _harness import run

    run("fll", sys.argv)
