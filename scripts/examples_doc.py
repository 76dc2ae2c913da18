#!/usr/bin/env python3
"""Writes docs/examples.md from the reports of the seven example studies.

Runs every studies/<name>.yaml with its own seed and samples into a temporary
folder (or reads earlier report folders given with --runs), and writes the
figures the examples document quotes, each read from a report CSV. The
document is stamped with the commit of the posebudget that ran the studies
(manifest.json) and each study's seed and samples.

    scripts/examples_doc.py                 run the studies, write docs/examples.md
    scripts/examples_doc.py --check         run them, compare with docs/examples.md
    scripts/examples_doc.py --runs DIR      use DIR/<study>/ instead of running
    scripts/examples_doc.py --keep DIR      run into DIR/<study>/ and keep them

It also writes the header of every CSV file the studies write into the
columns block at the end of docs/reports.md. --check exits 1 when any quoted
figure or header differs (the commit line aside: the figures must still be
reproduced by a later commit), and shows the difference; rerun without
--check to refresh the documents. Python 3 standard library only.
"""

import argparse
import csv
import difflib
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STUDIES = ["baseline", "budget", "layouts", "sweep", "layout_optimisation", "scenarios",
           "allocation"]
COMMIT_PREFIX = "Commit: "
METRIC_NAMES = {"position_inplane": "in-plane position", "position_normal": "normal position",
                "position_3d": "3-D position", "normality_angle": "normality",
                "rotation_angle": "rotation angle"}


# --- reading the reports ---------------------------------------------------

def rows(folder, name):
    with open(os.path.join(folder, name), newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def manifest(folder):
    with open(os.path.join(folder, "manifest.json"), encoding="utf-8") as handle:
        return json.load(handle)


def run_studies(binary, out, threads):
    for study in STUDIES:
        command = [binary, "run", os.path.join("studies", study + ".yaml"), "--out",
                   os.path.join(out, study), "--quiet", "--no-html"]
        if threads:
            command += ["--threads", str(threads)]
        print("examples_doc: running " + " ".join(command[1:3]), file=sys.stderr, flush=True)
        subprocess.run(command, cwd=ROOT, check=True)


# --- numbers at the precision their uncertainty justifies ------------------

def decimals_for(u):
    """Decimals that end on u's second significant digit (as the reports round)."""
    return max(0, 1 - int(math.floor(math.log10(u))))


def with_u(value, u):
    """value rounded to the decimal of u's second significant digit."""
    value, u = float(value), float(u)
    if u <= 0:
        return significant(value, 4)
    return "%.*f" % (decimals_for(u), value)


def interval(row, name, z=1.959963984540054):
    """"value [lo, hi]" of a figure with _ci_lo/_ci_hi (and _u, else u from the CI)."""
    lo, hi = float(row[name + "_ci_lo"]), float(row[name + "_ci_hi"])
    u = row.get(name + "_u") or (hi - lo) / (2 * z)
    return "%s [%s, %s]" % (with_u(row[name], u), with_u(lo, u), with_u(hi, u))


def quoted(row, name):
    """A figure the report already rounds to its u, with its interval, verbatim."""
    if not row[name + "_ci_lo"]:
        return row[name]
    return "%s [%s, %s]" % (row[name], row[name + "_ci_lo"], row[name + "_ci_hi"])


def significant(value, digits):
    value = float(value)
    if value == 0:
        return "0"
    decimals = max(0, digits - 1 - int(math.floor(math.log10(abs(value)))))
    return "%.*f" % (decimals, value)


def signed(text):
    return text if text.startswith("-") else "+" + text


# --- one section per study -------------------------------------------------

def table(header, body):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cells) + " |" for cells in body]
    return lines


def stamp(info):
    return "*`%s`: seed %s, `study.samples` %s (%s samples simulated in all).*" % (
        info["study_file"], info["seed"], info["samples_requested"], info["samples"])


def baseline_section(folder):
    summary = rows(folder, "summary.csv")
    find = {(r["metric"], r["stage"]): r for r in summary}
    body = []
    for metric in ("position_inplane", "position_normal", "normality_angle", "position_3d"):
        c, o = find[(metric, "compensated")], find[(metric, "open_loop")]
        body.append([METRIC_NAMES[metric], c["unit"], o["p95"], c["p50"], c["p95"], c["p99"],
                     c["spec_limit"], quoted(c, "conformance_pct")])
    holes = find[("holes", "compensated")]
    iterations = {(r["outcome"], r["iterations"]): r for r in rows(folder, "iterations.csv")}
    lines = ["## baseline: how good are the drilled holes?", "", stamp(manifest(folder)), ""]
    lines += table(["metric", "unit", "open-loop p95", "p50", "p95", "p99", "limit",
                    "% within limit [95 % CI]"], body)
    lines += ["", "Of %s hole-samples, **%s %%** [%s, %s] were drilled within every limit "
              "(summary.csv, row `holes`). The loop accepted %s %% of the holes at the first "
              "look and corrected %s %% once (iterations.csv)." % (
                  holes["n"], holes["conformance_pct"], holes["conformance_pct_ci_lo"],
                  holes["conformance_pct_ci_hi"],
                  significant(iterations[("converged", "0")]["pct"], 3),
                  significant(iterations[("converged", "1")]["pct"], 3)), ""]
    return lines


def budget_section(folder):
    budget = [r for r in rows(folder, "budget.csv") if r["scope"] == "panel"]
    lines = ["## budget: what to tighten first", "", stamp(manifest(folder)), "",
             "Whole panel, the three largest total indices ST per metric (budget.csv, rows "
             "sorted by ST), with the first-order index S1 and the linear variance share:", ""]
    body = []
    for metric in ("position_inplane", "position_normal", "normality_angle", "position_3d"):
        for r in [r for r in budget if r["metric"] == metric][:3]:
            body.append([METRIC_NAMES[metric], r["source"], interval(r, "st"), interval(r, "s1"),
                         significant(r["var_share_pct"], 3)])
    lines += table(["metric", "source", "ST [95 % CI]", "S1 [95 % CI]", "var_share_pct"], body)
    sums = ["%s %.2f" % (METRIC_NAMES[m], sum(float(r["st"]) for r in budget if r["metric"] == m))
            for m in ("position_inplane", "position_normal", "normality_angle", "position_3d")]
    lines += ["", "The sum of ST over every source: %s. Where it is well above 1 and S1 well "
              "below ST, the sources interact (the loop's stop rule couples them): rank by ST, "
              "not by the linear share." % ", ".join(sums), ""]
    return lines


def layouts_section(folder):
    layouts = rows(folder, "layouts.csv")
    metric = layouts[0]["metric"]
    lines = ["## layouts: where to put the reference holes", "", stamp(manifest(folder)), "",
             "Panel p95 of %s (%s) per layout and its paired difference to the first layout "
             "(layouts.csv):" % (METRIC_NAMES[metric], layouts[0]["unit"]), ""]
    body = []
    for r in [r for r in layouts if r["metric"] == metric]:
        diff = "" if r is layouts[0] else signed(interval(r, "p95_diff"))
        body.append([r["layout"], quoted(r, "p95"), diff, quoted(r, "holes_conformance_pct")])
    lines += table(["layout", "p95 [95 % CI]", "p95 − first [paired 95 % CI]",
                    "% holes within every limit"], body)
    loo = [r for r in rows(folder, "leave_one_out.csv")
           if r["metric"] == metric and r["layout"] == layouts[0]["layout"]]
    if loo:
        lines += ["", "Losing one reference hole of `%s` (leave_one_out.csv), growth of that "
                  "p95: %s." % (loo[0]["layout"], "; ".join(
                      "%s %s" % (r["removed_hole"], signed(interval(r, "p95_change"))
                                 if r["usable"] == "true" else "no frame") for r in loo))]
    return lines + [""]


def sweep_section(folder):
    sweep = rows(folder, "sweep.csv")
    allocation = rows(folder, "allocation.csv")
    parameter = list(sweep[0].keys())[0]
    lines = ["## sweep: how much tolerance can I allow", "", stamp(manifest(folder)), "",
             "`%s` against the %% of holes within every limit (sweep.csv; `bisection` rows are "
             "the allocation's refinement runs):" % parameter, ""]
    body = [[r[parameter], r["kind"], quoted(r, "holes_conformance_pct")] for r in sweep]
    lines += table([parameter, "kind", "% holes within every limit [95 % CI]"], body)
    for a in allocation:
        lines += ["", "Target %s %% (`%s`): allocated value **%s** [%s, %s], standard "
                  "uncertainty %s (crossing_u %s); bracket %s (%s %%) to %s (%s %%) after %s "
                  "refinement runs, status \"%s\" (allocation.csv)." % (
                      a["required_conformance_pct"], a["target"], a["allocated_value"],
                      a["allocated_value_ci_lo"], a["allocated_value_ci_hi"],
                      a["allocated_value_u"], a["crossing_u"],
                      a["largest_meeting_" + parameter], a["conformance_at_largest_pct"],
                      a["first_failing_" + parameter], a["conformance_at_failing_pct"],
                      a["refinement_runs"], a["status"])]
    return lines + [""]


def layout_optimisation_section(folder):
    verified = rows(folder, "layout_optimisation.csv")
    metric = verified[0]["metric"]
    search = rows(folder, "layout_search.csv")
    lines = ["## layout_optimisation: where the reference holes should go", "",
             stamp(manifest(folder)), "",
             "Every verified layout: its first-order objective (%s error, %s) and the Monte "
             "Carlo panel p95 of %s, paired against the workpiece's own layout "
             "(layout_optimisation.csv):" % (verified[0]["error"], verified[0]["objective"],
                                              METRIC_NAMES[metric]), ""]
    body = []
    for r in [r for r in verified if r["metric"] == metric]:
        first = r["role"] == "workpiece"
        body.append([r["layout"] + (" (winner)" if r["winner"] == "true" else ""), r["role"],
                     r["k"], significant(r["objective_mm"], 4), quoted(r, "p95"),
                     "" if first else signed(quoted(r, "p95_diff")),
                     "" if first else signed(quoted(r, "holes_conformance_diff_pct"))])
    lines += table(["layout", "role", "k", "objective (mm)", "p95 [95 % CI]",
                    "p95 − workpiece [paired CI]", "% holes within every limit − workpiece"],
                   body)
    winner = [r["layout"] for r in verified if r["winner"] == "true"][:1]
    holes = [h for h in rows(folder, "layout_optimisation_holes.csv") if h["layout"] in winner]
    if holes:
        lines += ["", "The winner's holes in surface coordinates (u, v) in mm "
                  "(layout_optimisation_holes.csv): %s." % "; ".join(
                      "%s (%.1f, %.1f) in %s" % (h["hole_id"], float(h["u_mm"]), float(h["v_mm"]),
                                                 h["zone"]) for h in holes)]
    statuses = sorted(set(r["status"] for r in search))
    lines += ["", "The search's starts ended on %d distinct layouts (layout_search.csv), "
              "status: %s." % (len(search), "; ".join(statuses)), ""]
    return lines


def scenarios_section(folder):
    scenarios = rows(folder, "scenarios.csv")
    metric = scenarios[0]["metric"]
    per = [r for r in scenarios if r["metric"] == metric]
    lines = ["## scenarios: what does a change buy", "", stamp(manifest(folder)), "",
             "Every scenario on the same samples, paired against the first (scenarios.csv; "
             "p95 of %s in %s):" % (METRIC_NAMES[metric], per[0]["unit"]), ""]
    body = []
    for i, r in enumerate(per):
        body.append([r["scenario"], quoted(r, "holes_conformance_pct"),
                     "" if i == 0 else signed(quoted(r, "holes_conformance_diff_pct")),
                     r["mean_iterations"], r["p95"],
                     "" if i == 0 else signed(quoted(r, "p95_diff")),
                     significant(r["first_look_pct"], 3),
                     significant(r["first_look_conformance_pct"], 3),
                     significant(r["corrected_conformance_pct"], 4)])
    lines += table(["scenario", "% holes within every limit", "− first [paired CI]",
                    "corrections per hole", "p95", "− first [paired CI]",
                    "% accepted at first look", "% of those within", "% of corrected within"],
                   body)
    lines += ["", "A hole accepted at the first look is drilled with its open-loop error: "
              "the loop only knows that the tracker saw it below δp. Where a change shrinks "
              "the open-loop error (a calibrated robot), more holes are accepted at the first "
              "look, and the last three columns show what that does to the yield.", ""]
    return lines


def allocation_section(folder):
    result = rows(folder, "cost_allocation.csv")
    lines = ["## allocation: the cheapest mix for a yield", "", stamp(manifest(folder)), "",
             "The allocation and its verification (cost_allocation.csv):", ""]
    body = []
    for r in result:
        if r["kind"] in ("parameter", "cycle_time", "total"):
            value = significant(r["value"], 4) if r["value"] else ""
            body.append([r["item"], r["kind"], value, "%.2f" % float(r["cost"]), r["status"]])
        elif r["kind"] == "conformance":
            renamed = {"c": r["value"], "c_ci_lo": r["ci_lo"], "c_ci_hi": r["ci_hi"]}
            body.append([r["item"], r["kind"], interval(renamed, "c"), "", r["status"]])
        else:
            body.append([r["item"], r["kind"], r["value"], "", r["status"]])
    lines += table(["item", "kind", "value", "cost", "status"], body)
    return lines + [""]


COLUMNS_BEGIN = "<!-- columns: written by scripts/examples_doc.py from the example runs -->"
COLUMNS_END = "<!-- end of columns -->"


def columns_block(runs):
    """Every CSV file the example studies write, with its header, for reports.md."""
    headers = {}
    for study in STUDIES:
        folder = os.path.join(runs, study)
        for name in sorted(os.listdir(folder)):
            if name.endswith(".csv") and name not in headers:
                with open(os.path.join(folder, name), newline="", encoding="utf-8") as handle:
                    headers[name] = (study, next(csv.reader(handle)))
    lines = [COLUMNS_BEGIN, "",
             "The header of every CSV file, as the example studies write it (the first study "
             "in `studies/` that writes the file). Where columns depend on the study (a metric's "
             "name and unit, a swept parameter's path) the example's names stand for them.", ""]
    for name in sorted(headers):
        study, header = headers[name]
        lines += ["**%s** (`studies/%s.yaml`, %d columns):" % (name, study, len(header)), "",
                  "```", ",".join(header), "```", ""]
    return lines + [COLUMNS_END]


def with_columns(text, runs):
    """`text` (reports.md) with its columns block replaced by this run's."""
    lines = text.split("\n")
    if lines.count(COLUMNS_BEGIN) != 1 or lines.count(COLUMNS_END) != 1:
        raise SystemExit("examples_doc: reports.md needs exactly one columns block (%s ... %s)" %
                         (COLUMNS_BEGIN, COLUMNS_END))
    begin, end = lines.index(COLUMNS_BEGIN), lines.index(COLUMNS_END)
    return "\n".join(lines[:begin] + columns_block(runs) + lines[end + 1:])


SECTIONS = [("baseline", baseline_section), ("budget", budget_section),
            ("layouts", layouts_section), ("sweep", sweep_section),
            ("layout_optimisation", layout_optimisation_section),
            ("scenarios", scenarios_section), ("allocation", allocation_section)]


def document(runs):
    commits = sorted(set(manifest(os.path.join(runs, s))["git_commit"] for s in STUDIES))
    if len(commits) != 1:
        raise SystemExit("examples_doc: the runs come from different commits: %s" % commits)
    lines = ["# Examples", "",
             "What the seven example studies in `studies/` give. Every figure below is read "
             "from the report CSVs of a run of the study with its own seed and samples, by "
             "`scripts/examples_doc.py`, which writes this file; do not edit it by hand. The "
             "test `docs_examples` (label `long`, Release builds) reruns the studies and fails "
             "when a figure here is no longer reproduced. Intervals are 95 % confidence "
             "intervals; what the columns mean is in [reports.md](reports.md), how the "
             "uncertainties are computed in [statistics.md](statistics.md).", "",
             COMMIT_PREFIX + "`%s` (posebudget's `git_commit` in every run's manifest.json; "
             "same seed and samples give byte-identical reports on any machine and any "
             "thread count)." % commits[0], ""]
    for study, section in SECTIONS:
        lines += section(os.path.join(runs, study))
    return "\n".join(lines).rstrip("\n") + "\n"


def without_commit(text):
    """The document's lines but its one commit line (a missing or second one is an error)."""
    lines = text.split("\n")
    kept = [line for line in lines if not line.startswith(COMMIT_PREFIX)]
    if len(lines) - len(kept) != 1:
        raise SystemExit("examples_doc: the document has not exactly one '%s' line" %
                         COMMIT_PREFIX.strip())
    return kept


def differences(shipped, generated, name):
    """Unified diff lines of two line lists (empty when equal)."""
    return list(difflib.unified_diff(shipped, generated, name + " (shipped)",
                                     name + " (from these runs)", lineterm=""))


def read(path):
    if not os.path.isfile(path):
        raise SystemExit("examples_doc: %s is missing" % path)
    with open(path, encoding="utf-8") as handle:
        return handle.read()


def check(examples, reports, docs):
    """0 when docs/examples.md (its commit line aside) and reports.md's columns are current."""
    diff = differences(without_commit(read(os.path.join(docs, "examples.md"))),
                       without_commit(examples), "docs/examples.md")
    diff += differences(read(os.path.join(docs, "reports.md")).split("\n"), reports.split("\n"),
                        "docs/reports.md")
    if diff:
        sys.stdout.writelines(line + "\n" for line in diff)
        print("examples_doc: figures or columns differ; rerun scripts/examples_doc.py to "
              "refresh the documents")
        return 1
    table_rows = sum(1 for line in examples.split("\n")
                     if line.startswith("| ") and "---" not in line)
    print("examples_doc: docs/examples.md reproduced (%d table rows), docs/reports.md's "
          "columns current (%d files)" % (table_rows, reports.count("\n```\n") // 2))
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--binary", default=os.path.join(ROOT, "build", "posebudget"))
    parser.add_argument("--runs", help="read DIR/<study>/ instead of running the studies")
    parser.add_argument("--keep", help="run into DIR/<study>/ and keep the reports")
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--docs", default=os.path.join(ROOT, "docs"),
                        help="the folder of examples.md and reports.md")
    parser.add_argument("--check", action="store_true",
                        help="compare with the documents instead of writing them")
    args = parser.parse_args()

    def generate(runs):
        return document(runs), with_columns(read(os.path.join(args.docs, "reports.md")), runs)

    if args.runs:
        examples, reports = generate(args.runs)
    else:
        with tempfile.TemporaryDirectory() as scratch:
            out = args.keep or scratch
            run_studies(os.path.abspath(args.binary), out, args.threads)
            examples, reports = generate(out)
    if args.check:
        return check(examples, reports, args.docs)
    for name, text in (("examples.md", examples), ("reports.md", reports)):
        with open(os.path.join(args.docs, name), "w", encoding="utf-8") as handle:
            handle.write(text)
    print("examples_doc: wrote %s/examples.md and the columns of reports.md" % args.docs)
    return 0


if __name__ == "__main__":
    sys.exit(main())
