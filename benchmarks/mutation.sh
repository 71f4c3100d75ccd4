#!/usr/bin/env bash
# Mutation testing of the colony rules and the map/metric code, then the score per module.
#
#   benchmarks/mutation.sh                         # every module in [tool.mutmut] only_mutate
#   benchmarks/mutation.sh 'antpath.aco.rules*'    # one module (mutmut's mutant-name glob)
#   JOBS=1 benchmarks/mutation.sh                  # worker processes (default 2)
#
# mutmut (3.x) copies src/ and tests/ into ./mutants (git-ignored), runs the fast test
# selection of pyproject's [tool.mutmut] once to learn which tests reach which function,
# then each mutant against the tests that reach it. Results are kept in mutants/ between
# runs, so a second run only checks new or changed mutants. Not in CI: a full run takes
# tens of minutes on two cores. docs/mutation.md lists the survivors and why.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS="${JOBS:-2}"

mutmut run --max-children "$JOBS" "$@" > mutants-run.log 2>&1 || {
    status=$?
    tail -20 mutants-run.log
    echo "mutmut run failed (exit $status); full log in mutants-run.log" >&2
    exit "$status"
}
mv mutants-run.log mutants/run.log

python - <<'EOF'
"""Score per module: killed (timeouts and segfaults count as killed) / checked mutants."""
import json
from pathlib import Path

KILLED = {1, 3, 36, 24, -24, 152, 255, -11, -9, 37}
rows = []
for meta in sorted(Path("mutants/src").rglob("*.py.meta")):
    codes = json.loads(meta.read_text())["exit_code_by_key"]
    checked = {k: c for k, c in codes.items() if c is not None and c != 34}  # not run / skipped
    killed = sum(c in KILLED for c in checked.values())
    survived = sorted(k for k, c in checked.items() if c not in KILLED)
    module = str(meta.relative_to("mutants/src"))[: -len(".meta")]
    rows.append((module, killed, len(checked), len(codes) - len(checked), survived))
print(f"{'module':32} {'killed':>7} {'checked':>8} {'score':>7} {'unchecked':>10}")
for module, killed, checked, unchecked, _ in rows:
    score = f"{100 * killed / checked:.1f}%" if checked else "-"
    print(f"{module:32} {killed:7d} {checked:8d} {score:>7} {unchecked:10d}")
for module, _, _, _, survived in rows:
    for name in survived:
        print(f"survived: {name}")
EOF
