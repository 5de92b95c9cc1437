#!/usr/bin/env python3
"""scripts/docs_tables.py --check must fail where a document disagrees with the results.

On copies in a temporary folder (the real documents are never touched): a verbatim copy of
docs/paper-comparison.md passes; the same copy with one digit of a generated table changed
fails (exit 1) naming the copy and the region, and --write restores it; edited prose outside
the regions still passes; broken links and anchors fail, naming each, while links that resolve
and links inside code spans do not; an unknown region name is refused (exit 2).

    python3 tests/docs/test_docs_tables.py REPO_ROOT
"""
import re
import subprocess
import sys
import tempfile
from pathlib import Path

root = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parents[2])
script = root / "scripts" / "docs_tables.py"
results = root / "tests" / "data" / "study" / "paper_results.json"
problems = []


def check(doc, *extra):
    cmd = [sys.executable, str(script), "--check", "--root", str(root), "--results", str(results),
           "--docs", str(doc), *extra]
    return subprocess.run(cmd, capture_output=True, text=True)


def expect(ok, what, run=None):
    if not ok:
        problems.append(what + (f"\n  exit {run.returncode}\n  stdout: {run.stdout}\n  stderr: {run.stderr}" if run else ""))


with tempfile.TemporaryDirectory() as tmp:
    tmp = Path(tmp)
    original = (root / "docs" / "paper-comparison.md").read_text(encoding="utf-8")

    copy = tmp / "paper-comparison.md"
    copy.write_text(original, encoding="utf-8")
    r = check(copy, "--no-links")
    expect(r.returncode == 0, "a verbatim copy of docs/paper-comparison.md must pass", r)

    # One digit of our first RMS bias in the m = 5 timing table, changed.
    region = re.search(r"<!-- BEGIN generated:timing-m5 -->\n(.*?)<!-- END generated:timing-m5 -->", original, re.S)
    expect(region is not None, "docs/paper-comparison.md has no generated:timing-m5 region")
    if region:
        number = re.search(r"\*\*(\d+\.\d+)\*\*", region.group(1))
        old = number.group(1)
        new = old[:-1] + str((int(old[-1]) + 1) % 10)
        body = region.group(1).replace(f"**{old}**", f"**{new}**", 1)
        doctored = tmp / "doctored.md"
        doctored.write_text(original[:region.start(1)] + body + original[region.end(1):], encoding="utf-8")
        r = check(doctored, "--no-links")
        expect(r.returncode == 1, f"changing {old} to {new} in generated:timing-m5 must fail the check", r)
        expect("doctored.md" in r.stderr and "generated:timing-m5" in r.stderr,
               "the failure must name the document and the region", r)
        expect("generated:visibility" not in r.stderr, "only the changed region may be reported", r)
        w = subprocess.run([sys.executable, str(script), "--write", "--root", str(root), "--results", str(results),
                            "--docs", str(doctored)], capture_output=True, text=True)
        expect(w.returncode == 0 and doctored.read_text(encoding="utf-8") == original,
               "--write must restore the doctored copy to the original", w)

    # Prose outside the regions is the author's: editing it is no disagreement.
    prose = tmp / "prose.md"
    prose.write_text(original.replace("The ordering holds.", "The ordering still holds.", 1), encoding="utf-8")
    r = check(prose, "--no-links")
    expect(r.returncode == 0, "edited prose outside the regions must pass", r)

    # Links: relative targets must exist, anchors must name a heading; code is not a link.
    links = tmp / "links.md"
    links.write_text("# Links\n\n[ok](paper-comparison.md), [ok anchor](paper-comparison.md#lunar-uere-for-every-m),"
                     " [self](#links), [web](https://example.org/x.md)\n"
                     "[gone](missing.md) and [bad anchor](paper-comparison.md#no-such-heading)\n"
                     "`[in code](ignored.md)`\n\n```\n[in a block](ignored-too.md)\n```\n", encoding="utf-8")
    r = check(links)
    expect(r.returncode == 1, "a broken link must fail the check", r)
    expect("'missing.md'" in r.stderr and "no-such-heading" in r.stderr, "each broken link must be named", r)
    expect("ignored" not in r.stderr and "'paper-comparison.md'" not in r.stderr and "#links" not in r.stderr
           and "example.org" not in r.stderr, "links that resolve, web links and code must not be reported", r)

    unknown = tmp / "unknown.md"
    unknown.write_text("<!-- BEGIN generated:no-such-table -->\n<!-- END generated:no-such-table -->\n", encoding="utf-8")
    r = check(unknown, "--no-links")
    expect(r.returncode == 2 and "no-such-table" in r.stderr, "an unknown region must be refused (exit 2)", r)

for p in problems:
    print("FAIL:", p, file=sys.stderr)
print(f"test_docs_tables: {'FAILED' if problems else 'ok'} ({len(problems)} problem(s))")
sys.exit(1 if problems else 0)
