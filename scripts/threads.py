"""scripts/threads: the physics tests' recorded figures on one thread against two.

ctest sets each test's OMP_NUM_THREADS itself (tests/CMakeLists.txt), so the thread count is
changed here by running the test binaries directly. A test's tolerance is to cover what both
thread counts measure (docs/validation.md, "One thread against two")."""
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
THREADS = (1, 2)
# Tests that compare thread counts themselves and need two or more (left out on one thread).
NEEDS_TWO = "DamBreak.SameThreadCountGivesIdenticalResults"


def slow_binaries():
    """The test executables labelled slow in tests/CMakeLists.txt (the physics runs)."""
    with open(os.path.join(ROOT, "tests", "CMakeLists.txt")) as f:
        return re.findall(r"mpsfem_test\((\w+)\s+LABEL\s+slow\b", f.read())


def run(binary, threads, out, filter_):
    """Runs one binary on `threads` threads; its figures: {test.property: value} and failures."""
    xml = os.path.join(out, f"{binary}_{threads}.xml")
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), GTEST_OUTPUT=f"xml:{xml}")
    args = [os.path.join(os.environ.get("MPSFEM_BUILD_DIR", os.path.join(ROOT, "build")), "bin", binary)]
    if filter_ or threads < 2:
        args.append(f"--gtest_filter={filter_ or '*'}" + (f"-{NEEDS_TWO}" if threads < 2 else ""))
    with open(os.path.join(out, f"{binary}_{threads}.log"), "w") as log:
        subprocess.run(args, env=env, stdout=log, stderr=subprocess.STDOUT, check=False)
    figures, failed = {}, []
    if os.path.exists(xml):
        for case in ET.parse(xml).iter("testcase"):
            name = f"{case.get('classname')}.{case.get('name')}"
            if case.find("failure") is not None:
                failed.append(name)
            for p in case.iter("property"):
                figures[f"{name}: {p.get('name')}"] = p.get("value")
    return figures, failed


def main(argv):
    out = argv[1] if len(argv) > 1 else os.path.join(ROOT, "out", "threads")
    filter_ = argv[2] if len(argv) > 2 else ""
    os.makedirs(out, exist_ok=True)
    figures = {n: {} for n in THREADS}
    for binary in slow_binaries():
        for n in THREADS:
            found, failed = run(binary, n, out, filter_)
            figures[n].update(found)
            for name in failed:
                print(f"{name} failed on {n} thread(s) (log: {out}/{binary}_{n}.log)")
    keys = sorted(set(figures[1]) | set(figures[2]))
    differ = [k for k in keys if figures[1].get(k) != figures[2].get(k)]
    for k in differ:
        print(f"{k}: {figures[1].get(k)} on one thread, {figures[2].get(k)} on two")
    print(f"scripts/threads: {len(keys) - len(differ)} figures alike on one and two threads, "
          f"{len(differ)} differ; logs and XML in {out}")


if __name__ == "__main__":
    main(sys.argv)
