#!/usr/bin/env python3
"""make mutate: the project's own mutation self-test (docs/validate.md).

Each mutant of tests/mutate/mutants.txt replaces one exact piece of text in
one file.  On a scratch copy of the committed tree (git archive HEAD) the
driver checks that `make test` and `make validate` pass unmutated, then for
each mutant: applies it (a mutant whose text is not found exactly once is
STALE, reported, never counted as killed), runs `make test`; if that passes,
`make validate`; restores the file.  A mutant is killed by the first of them
that fails, and the report names the failing test programs or scenes.
Survivors listed as `equivalent:` in the file (with the argument why) are
reported as such and do not count against the score.

    python3 tests/mutate/mutate.py [--list FILE] [--only ID,ID] [--shard I/N] [--keep] [--both] [--report FILE]
    python3 tests/mutate/mutate.py --merge A.json B.json ... [--report FILE]

--shard I/N seeds only the I-th of every N mutants (in list order), in its
own scratch copy, so N runs share the machine's cores (make mutate-shards
runs two); each writes its rows next to its report as FILE.json, and
--merge joins those into one report.

--both runs `make validate` on every mutant, also those `make test` killed,
and reports how many the POV-Ray comparison catches on its own (a FAIL of
a check other than the scene's `expect` entries, in report/results.json).
"""
import json
import os, re, shutil, subprocess, sys, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def parse_mutants(path):
    muts, cur = [], None
    key = None
    for line in open(path, encoding="utf-8"):
        line = line.rstrip("\n")
        if line.startswith("## "):
            m = re.match(r"## (\S+) \[([^\]]+)\] (.*)", line)
            if not m:
                sys.exit("%s: bad header: %s" % (path, line))
            cur = {"id": m.group(1), "class": m.group(2), "what": m.group(3), "file": None, "find": "",
                   "repl": "", "equivalent": None}
            muts.append(cur)
            key = None
        elif cur is None or line.startswith("#") and not line.startswith("##"):
            continue
        elif re.match(r"(file|find|repl|equivalent): ?", line):
            key, val = line.split(":", 1)
            val = val[1:] if val.startswith(" ") else val
            cur[key] = val if key != "find" and key != "repl" else val
        elif key in ("find", "repl") and line.startswith("|"):
            cur[key] += "\n" + line[1:]
    for m in muts:
        if not m["file"] or not m["find"]:
            sys.exit("%s: mutant %s needs file: and find:" % (path, m["id"]))
    return muts


def run(cmd, cwd, log, timeout):
    with open(log, "w") as f:
        try:
            p = subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT, timeout=timeout)
            return p.returncode
        except subprocess.TimeoutExpired:
            f.write("\nmutate: timed out after %d s\n" % timeout)
            return 124


def failed_tests(log):
    txt = open(log, errors="replace").read()
    m = re.search(r"failed test programs:(.*)", txt)
    return m.group(1).split() if m else ["build or run failure"]


def failed_scenes(log):
    txt = open(log, errors="replace").read()
    bad = re.findall(r"verdict (\S+): FAIL", txt)
    bad += ["doctored: " + d for d in re.findall(r"^(doctored [^:]*): (?!.*as it must)", txt, re.M)]
    return bad or ["validate failed"]


def pov_caught(d, log):
    """How the POV-Ray comparison alone catches the mutant: "scenes" when a
    check other than an `expect` entry FAILs in report/results.json (the
    solver against POV-Ray's renders and traces), "doctored" when only
    compare's self-test on doctored POV-Ray outputs (tests/compare-doctored.sh)
    does not fail as it must, else False."""
    try:
        r = json.load(open(os.path.join(d, "report", "results.json")))
    except (OSError, ValueError):
        r = {}
    if any(c.get("verdict") == "FAIL" and c.get("pass") != "expect" and not c.get("xfail")
           for sc in r.get("scenes", []) for c in sc.get("checks", [])):
        return "scenes"
    txt = open(log, errors="replace").read() if os.path.exists(log) else ""
    if re.search(r"^doctored .*: (?!.*as it must)", txt, re.M):
        return "doctored"
    return False


def scratch_copy(keep):
    d = tempfile.mkdtemp(prefix="raylab-mutate-")
    tar = subprocess.run(["git", "archive", "HEAD"], cwd=ROOT, stdout=subprocess.PIPE, check=True).stdout
    subprocess.run(["tar", "-x", "-C", d], input=tar, check=True)
    cache = os.path.join(ROOT, ".cache", "pov")
    if os.path.isdir(cache):  # unchanged SDL is not rendered again
        shutil.copytree(cache, os.path.join(d, ".cache", "pov"))
    return d


def merge(args):
    files = []
    for a in args[args.index("--merge") + 1:]:
        if a.startswith("--"):
            break
        files.append(a)
    report = args[args.index("--report") + 1] if "--report" in args else "mutate-report.md"
    rows, secs = [], 0
    for f in files:
        j = json.load(open(f))
        secs = max(secs, j["secs"])
        rows += [(m, res, by) for m, res, by in j["rows"]]
    order = {m["id"]: i for i, m in enumerate(parse_mutants(os.path.join(HERE, "mutants.txt")))}
    rows.sort(key=lambda r: order.get(r[0]["id"], len(order)))
    write_report(rows, report, secs)
    return verdict(rows)


def verdict(rows):
    counted = [r for r in rows if r[1] in ("killed", "SURVIVED")]
    killed = sum(1 for r in rows if r[1] == "killed")
    return 0 if counted and killed >= 0.95 * len(counted) and not any(r[1] == "STALE" for r in rows) else 1


def main():
    args = sys.argv[1:]
    if "--merge" in args:
        return merge(args)
    only = None
    report = None
    keep = "--keep" in args
    both = "--both" in args
    if "--only" in args:
        only = set(args[args.index("--only") + 1].split(","))
    if "--report" in args:
        report = args[args.index("--report") + 1]
    # --list FILE: another list in the same format (faults written by someone
    # who has not read this one, for an estimate not tuned to the checks)
    lst = args[args.index("--list") + 1] if "--list" in args else os.path.join(HERE, "mutants.txt")
    muts = parse_mutants(lst)
    if only:
        muts = [m for m in muts if m["id"] in only]
    if "--shard" in args:
        i, n = (int(x) for x in args[args.index("--shard") + 1].split("/"))
        if not 1 <= i <= n:
            sys.exit("mutate: --shard I/N needs 1 <= I <= N")
        muts = muts[i - 1::n]
    d = scratch_copy(keep)
    logs = os.path.join(d, "mutate-logs")
    os.makedirs(logs)
    print("mutate: scratch copy in %s, %d mutants" % (d, len(muts)), flush=True)
    t0 = time.time()
    for step, cmd in (("test", ["make", "-s", "test"]), ("validate", ["make", "-s", "validate"])):
        if run(cmd, d, os.path.join(logs, "base-%s.log" % step), 1800) != 0:
            sys.exit("mutate: the unmutated tree fails make %s (%s): fix that first" % (step, logs))
    print("mutate: unmutated tree passes make test and make validate (%.0f s)" % (time.time() - t0), flush=True)
    rows = []
    for m in muts:
        path = os.path.join(d, m["file"])
        text = open(path, encoding="utf-8").read() if os.path.exists(path) else ""
        if text.count(m["find"]) != 1:
            rows.append((m, "STALE", "text found %d times" % text.count(m["find"])))
            print("%-5s STALE (text found %d times)" % (m["id"], text.count(m["find"])), flush=True)
            continue
        open(path, "w", encoding="utf-8").write(text.replace(m["find"], m["repl"], 1))
        t1 = time.time()
        log = os.path.join(logs, m["id"] + "-test.log")
        pov = None
        if run(["make", "-s", "test"], d, log, 1200) != 0:
            res, by = "killed", "make test: " + " ".join(failed_tests(log))
            if both:
                vlog = os.path.join(logs, m["id"] + "-validate.log")
                run(["make", "-s", "validate"], d, vlog, 1800)
                pov = pov_caught(d, vlog)
        else:
            log = os.path.join(logs, m["id"] + "-validate.log")
            if run(["make", "-s", "validate"], d, log, 1800) != 0:
                res, by = "killed", "make validate: " + " ".join(failed_scenes(log))
            else:
                res, by = ("equivalent" if m["equivalent"] else "SURVIVED"), m["equivalent"] or ""
            pov = pov_caught(d, log) if both else None
        open(path, "w", encoding="utf-8").write(text)
        m["pov"] = pov
        rows.append((m, res, by))
        print("%-5s %-10s %4.0f s  %s" % (m["id"], res, time.time() - t1, by), flush=True)
    report = report or os.path.join(d, "mutate-report.md")
    write_report(rows, report, time.time() - t0)
    with open(report + ".json", "w") as f:
        json.dump({"secs": time.time() - t0, "rows": rows}, f)
    if not keep:
        shutil.rmtree(d, ignore_errors=True)
    return verdict(rows)


def write_report(rows, path, secs):
    counted = [r for r in rows if r[1] in ("killed", "SURVIVED")]
    killed = sum(1 for r in rows if r[1] == "killed")
    score = 100.0 * killed / len(counted) if counted else 0
    lines = ["# make mutate", "",
             "%d mutants: %d killed, %d survived, %d equivalent (argued in tests/mutate/mutants.txt), %d stale; "
             "score %.1f%% of the non-equivalent ones (%.0f s)." % (
                 len(rows), killed, sum(1 for r in rows if r[1] == "SURVIVED"),
                 sum(1 for r in rows if r[1] == "equivalent"), sum(1 for r in rows if r[1] == "STALE"), score, secs),
             "", "| id | class | fault | result | killed by / why | POV-Ray comparison alone |", "|---|---|---|---|---|---|"]
    for m, res, by in rows:
        pv = {None: "", "scenes": "caught", "doctored": "caught (doctored inputs)", False: "missed"}[m.get("pov")]
        lines.append("| %s | %s | %s | %s | %s | %s |" % (m["id"], m["class"], m["what"], res, by.replace("|", "/"), pv))
    judged = [r for r in counted if r[0].get("pov") is not None]
    if judged:
        npov = sum(1 for r in judged if r[0]["pov"])
        ndoc = sum(1 for r in judged if r[0]["pov"] == "doctored")
        lines[2] += (" The POV-Ray comparison on its own (make validate without the scenes' expect checks) caught "
                     "%d of %d (%.1f%%): %d by comparing the scenes, %d more only by its self-test on doctored "
                     "POV-Ray outputs." % (npov, len(judged), 100.0 * npov / len(judged), npov - ndoc, ndoc))
    open(path, "w").write("\n".join(lines) + "\n")
    print("\n".join(lines[:3]))
    print("mutate: report in %s" % path)


if __name__ == "__main__":
    sys.exit(main())
