"""Numbers of the documentation read from the benchmark records, not typed by hand.

The benchmarks write JSON records to ``benchmarks/results/`` (commit, date, machine,
settings, rows). A page quotes a figure with the ``bench`` role::

    {bench}`mobo_test:rows[problem=osy].driver.median|.4f`

(record ``mobo_test.json``; a path of keys, ``[key=value]`` selects the row of a list
whose ``key`` is ``value``, ``[key=value,other=value]`` the row matching both, ``[3]``
by index; after ``|`` a format spec, or ``len``: the length of a list), and includes a
table rendered from a record with ``{include} generated/<name>.md`` (``TABLES``). A path
that a record lacks is an error of the build (CI builds with warnings as errors), so a
page cannot quote a figure the benchmarks no longer write.
"""

import json
import pathlib
import re
import statistics

RESULTS = pathlib.Path(__file__).resolve().parents[1] / "benchmarks" / "results"


def record(name):
    """The JSON record ``benchmarks/results/<name>.json``."""
    path = RESULTS / f"{name}.json"
    if not path.is_file():
        raise KeyError(f"no benchmark record {path.name} in benchmarks/results/")
    rec = json.loads(path.read_text())
    if isinstance(rec, dict):
        rec["_name"] = name  # where it lives, for the provenance line
    return rec


def lookup(spec):
    """The value ``spec`` = ``record:path[|format]`` names, formatted."""
    name, _, rest = spec.partition(":")
    path, _, fmt = rest.partition("|")
    value = record(name.strip())
    for part in re.findall(r"[^.\[\]]+|\[[^\]]*\]", path.strip()):
        if part.startswith("["):
            key = part[1:-1]
            if "=" in key:
                wanted = dict(c.split("=", 1) for c in key.split(","))
                matches = [r for r in value
                           if all(str(r.get(f)) == v for f, v in wanted.items())]
                if len(matches) != 1:
                    raise KeyError(f"{spec}: {len(matches)} rows with {key}")
                value = matches[0]
            else:
                value = value[int(key)]
        else:
            if part not in value:
                raise KeyError(f"{spec}: no {part!r} (has {sorted(value)[:12]})")
            value = value[part]
    if fmt == "len":  # how many: the length of a list
        return str(len(value))
    return format(value, fmt) if fmt else str(value)


def bench_role(name, rawtext, text, lineno, inliner, options=None, content=None):
    """Docutils role ``bench``: the figure of a benchmark record, as text."""
    from docutils import nodes

    try:
        return [nodes.Text(lookup(text))], []
    except (KeyError, IndexError, ValueError, TypeError) as err:
        msg = inliner.reporter.error(f"bench role: {err}", line=lineno)
        return [inliner.problematic(rawtext, rawtext, msg)], [msg]


def _ratio(row, key, fmt=".4f"):
    if key not in row:
        return "-"
    stats = row[key]
    return (f"{stats['median']:{fmt}} ({stats['min']:{fmt}}-{stats['max']:{fmt}})"
            if stats["min"] != stats["max"] else f"{stats['median']:{fmt}}")


def mobo_table(rec):
    """A bench_mobo record as a table: one row per problem, every method measured."""
    rows = rec["rows"]
    has = {k: any(k in r for r in rows) for k in ("botorch", "nsga2_same")}
    head = ["problem (d, m, c)", "set", "MOBO"]
    if has["botorch"]:
        head += ["BoTorch qLogNEHVI"]
    if has["nsga2_same"]:
        head += ["NSGA-II same", "NSGA-II 10x", "MOBO / NSGA-II 10x"]
    head += ["bound (given DoE)", "s/it MOBO" + (", BoTorch" if has["botorch"] else "")]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for r in rows:
        cells = [f"{r['problem']} ({r['d']}, {r['m']}, {r['c']})", r["set"],
                 _ratio(r, "driver")]
        if has["botorch"]:
            cells.append(_ratio(r, "botorch"))
        if has["nsga2_same"]:
            ratio = (f"{r['driver']['median'] / r['nsga2_10x']['median']:.4f}"
                     if "driver" in r and "nsga2_10x" in r and r["nsga2_10x"]["median"] > 0
                     else "-")
            cells += [_ratio(r, "nsga2_same"), _ratio(r, "nsga2_10x"), ratio]
        bound = "-" if r["bound"] != r["bound"] else f"{r['bound']:.4f}"
        doe = r.get("given_doe")
        cells.append(bound + ("" if doe is None or doe != doe else f" ({doe:.4f})"))
        speed = [f"{r[k]:.2f}" for k in ("driver_s_per_it", "botorch_s_per_it") if k in r]
        cells.append(", ".join(speed) or "-")
        lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    settings = rec.get("settings", {})
    for key, what in (("meets_nsga2_10x", "at least NSGA-II 10x or within 0.1 % of what "
                                          "the DoE allows"),
                      ("meets_botorch", "at least BoTorch's median")):
        judged = [r for r in rows if key in r]
        if judged:
            below = [r["problem"] for r in judged if not r[key]]
            lines += ["", f"The driver's median is {what} on {len(judged) - len(below)} of "
                      f"{len(judged)} problems" + (f" (not on {', '.join(below)})."
                                                   if below else ".")]
    if rec.get("complete") is False:
        lines += ["", "**Incomplete record**: the run stopped after these problems "
                  f"(of {', '.join(settings.get('problems', []))})."]
    lines += ["", f"Seeds 0-{settings.get('seeds', 1) - 1}, {settings.get('infill')} "
              f"infills, batches of {settings.get('batch', 1)}, driver options "
              f"{settings.get('options') or 'the defaults'}."]
    return "\n".join(lines) + "\n" + _provenance(rec)


def _provenance(rec):
    settings = rec.get("settings", {})
    command = settings.get("command", rec.get("benchmark", "?"))
    if "_name" in rec:  # the record as the repository keeps it, wherever it was written
        command = re.sub(r"--json \S+", f"--json benchmarks/results/{rec['_name']}.json",
                         command)
    cpus = (rec.get("machine") or {}).get("cpus")
    return (f"\nMeasured by `{command}` at commit "
            f"`{rec.get('commit', 'unknown')[:10]}` on {rec.get('date', '?')[:10]}"
            + (f" ({cpus} cores)" if cpus else "") + ".\n")


def codesign_table(rec):
    """bench_codesign: where the time of the paper-scale run goes, before and after."""
    rows = rec["rows"]
    cold = rec["cold_evaluation_s"]

    def per_iteration(r):
        designs = (r["n"] - rec["settings"]["initial"] - rec["settings"]["validate"]) / max(
            r["iterations"], 1)
        return f"{r['overhead']:.2f} s ({designs:g} design{'s' if designs != 1 else ''})"

    lines = [("wall time, total", lambda r: f"{r['total']:.1f} s"),
             ("DoE / infill / validation evaluations (wall)",
              lambda r: " / ".join(f"{r['evaluation'][k]:.1f}"
                                   for k in ("doe", "infill", "validation")) + " s"),
             ("surrogate fits / acquisition",
              lambda r: f"{r['fit']:.1f} / {r['acquisition']:.1f} s"),
             ("set-up, report, figures", lambda r: f"{r['report']:.1f} s"),
             ("trajectory optimizations (compute, all processes)",
              lambda r: f"{r['trajectories']:.1f} s"),
             ("aero chain (compute, all processes)", lambda r: f"{r['aero']:.1f} s"),
             ("fit + acquisition per infill iteration", per_iteration),
             ("failed evaluations", lambda r: f"{r['failed']} of {r['n']}"),
             ("hypervolume (each run's own reference point)", lambda r: f"{r['hv']:.6f}"),
             (f"total / one cold evaluation of the default design ({cold:.2f} s)",
              lambda r: f"{r['total_per_cold']:.0f}")]
    names = {"before": "before: `workers=1, batch_size=1, warm_start=False`",
             "after": "after: defaults"}
    out = ["| | " + " | ".join(names.get(r["label"], r["label"]) for r in rows) + " |",
           "|" + " --- |" * (len(rows) + 1)]
    for name, cell in lines:
        cells = [cell(r) for r in rows]
        if len(rows) == 2 and name == "wall time, total":
            cells[1] += f" ({rec['speedup']:.2f}x faster)"
        if len(rows) == 2 and name.startswith("hypervolume"):
            cells[1] += f" ({rec['hv_ratio']:.4f})"
        out.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n" + _provenance(rec)


def codesign_results_table(rec):
    """The default run's Table I (``study.report.table1``) from bench_codesign's record."""
    from uas_codesign_mdao.study.report import table1

    after = [r for r in rec["rows"] if r["label"] == "after"][0]["study"]
    return table1(after) + _provenance(rec)


def parallel_rounds_table(rec):
    """bench_parallel part 1: the interleaved rounds of the speed-up variants."""
    runs = {r["label"]: r for r in rec["rows"]}
    labels = [k for k in rec["rounds"][0] if k != "ceiling"]
    out = ["| round | ceiling (bare model) | " + " | ".join(labels) + " |",
           "|" + " --- |" * (len(labels) + 2)]
    for k, rnd in enumerate(rec["rounds"]):
        c = rnd["ceiling"]
        cells = [f"{rnd[labels[0]]['wall']:.1f} s"] + [
            f"{rnd[x]['wall']:.1f} s ({rnd[x]['speedup']:.2f}x, steal {rnd[x]['steal']:.0%})"
            for x in labels[1:]]
        out.append(f"| {k + 1} | {c['ratio']:.2f}x (steal {c['steal']:.0%}) | "
                   + " | ".join(cells) + " |")
    out.append("| median of the ratios | | | " + " | ".join(
        f"{runs[x]['speedup']:.2f}x" for x in labels[1:]) + " |")
    base = runs[labels[0]]["wall"]
    out.append("| fastest runs | | " + " | ".join(
        f"{runs[x]['wall']:.1f} s" + ("" if x == labels[0] else
                                     f" ({base / runs[x]['wall']:.2f}x)")
        for x in labels) + " |")
    same = all(r.get("same_designs", True) for r in rec["rows"])
    out.append("")
    out.append("The same designs in every variant and every run: "
               + ("yes (checked)." if same else "**no**."))
    return "\n".join(out) + "\n" + _provenance(rec)


def parallel_batches_table(rec):
    """bench_parallel part 2: hypervolume at equal evaluations for q = 1, 2, 4."""
    out = ["| problem | q = 1 | q = 2 | q = 4 | loss q = 2, q = 4 |",
           "| --- | --- | --- | --- | --- |"]
    for r in rec["rows"]:
        out.append(f"| {r['problem']} | " + " | ".join(_ratio(r, f"q{q}") for q in (1, 2, 4))
                   + f" | {r['loss_q2']:.2%}, {r['loss_q4']:.2%} |")
    return "\n".join(out) + "\n" + _provenance(rec)


def trajectory_table(rec):
    """bench_trajectory: cold, warm, CasADi's AD and SLSQP with finite differences."""
    out = ["| objective | cold | warm (kL 3 % off) | CasADi AD, cold | "
           "SciPy SLSQP, finite differences |", "| --- | --- | --- | --- | --- |"]
    for s in rec["summary"]:
        slsqp = "-" if s["slsqp_ratio"] is None else (
            f"{s['slsqp_ratio']:.1f}x slower, objective {s['slsqp_gap_min']:+.2%} to "
            f"{s['slsqp_gap_max']:+.2%} of ours")
        out.append(f"| {s['objective']} | {s['cold_s']:.2f} s ({s['cold_iterations_min']}-"
                   f"{s['cold_iterations_max']} iterations) | "
                   + ("-" if s["warm_s"] is None else f"{s['warm_s']:.2f} s")
                   + f" | {s['casadi_ad_s']:.2f} s ({s['casadi_ad_ratio']:.1f}x) | {slsqp} |")
    return "\n".join(out) + "\n" + _provenance(rec)


def _missions_provenance(rec):
    prov = rec.get("provenance", {})
    return (f"\n\nRecorded in `benchmarks/results/{rec['_name']}.json` (commit "
            f"`{str(prov.get('commit', 'unknown'))[:10]}`"
            + (", with uncommitted changes" if prov.get("dirty") else "") + ").\n")


def missions_table(rec):
    """bench_missions: converged and passing solves per objective, before and after."""
    out = ["| | effectiveness | efficiency | all | solve, median per objective |",
           "| --- | --- | --- | --- | --- |"]
    for label, total in rec["totals"].items():
        rows = [r for r in rec["rows"] if r["set"] == label]
        ok = {o: sum(bool(r["ok"]) for r in rows if r["objective"] == o)
              for o in ("effectiveness", "efficiency")}
        n = {o: sum(r["objective"] == o for r in rows) for o in ok}
        both = sum(ok.values())
        out.append(f"| {label} | {ok['effectiveness']}/{n['effectiveness']} | "
                   f"{ok['efficiency']}/{n['efficiency']} | {both}/{len(rows)} "
                   f"({both / len(rows):.0%}) | "
                   f"{total['time_effectiveness']['solve_median']:.2f} s, "
                   f"{total['time_efficiency']['solve_median']:.2f} s |")
    return "\n".join(out).replace("%)", " %)") + _missions_provenance(rec)


def missions_per_mission(rec):
    """bench_missions: per mission, the designs whose solves converged and pass the check."""
    objectives = ("effectiveness", "efficiency")
    out = ["| mission | effectiveness | efficiency | both | median solve [s] |",
           "| --- | --- | --- | --- | --- |"]
    missions = list(dict.fromkeys(r["mission"] for r in rec["rows"]))
    for mission in missions:
        rows = [r for r in rec["rows"] if r["mission"] == mission]
        designs = list(dict.fromkeys(r["design"] for r in rows))
        ok = {(r["design"], r["objective"]) for r in rows if r["ok"]}
        cells = [f"{sum((d, o) in ok for d in designs)}/{len(designs)}" for o in objectives]
        both = sum(all((d, o) in ok for o in objectives) for d in designs)
        times = [statistics.median(r["solve_time"] for r in rows if r["objective"] == o)
                 for o in objectives]
        out.append(f"| {mission} | {cells[0]} | {cells[1]} | {both}/{len(designs)} | "
                   f"{times[0]:.1f}, {times[1]:.1f} |")
    return "\n".join(out) + _missions_provenance(rec)


def fidelity_table(rec):
    """bench_fidelity: how each flat-model variant ranks the designs."""
    out = ["| model (`bench_fidelity.py` label: settings) | best L/D | J1-J2 rank correlation "
           "(all / stable) | J1 with kD | J1 spread, stable | J2 spread, stable | converged |",
           "| --- | --- | --- | --- | --- | --- | --- |"]
    for label, m in rec["summary"].items():
        model = rec["settings"]["models"][label]
        what = ", ".join(f"{k}={v}" for k, v in model.items())
        lo, hi = m["LD_max_range"]
        out.append(f"| `{label}`: {what} | {lo:.1f}-{hi:.1f} | {m['rho_J1_J2']:+.2f} / "
                   f"{m['rho_J1_J2_stable']:+.2f} | {m['rho_J1_kD']:+.2f} | "
                   f"{m['J1_spread_stable']:.1%} | {m['J2_spread_stable']:.2%} | "
                   f"{m['converged']} |")
    return "\n".join(out).replace("%", " %") + "\n" + _provenance(rec)


#: the paper's Table I against its default design (J1, J2), as the paper prints it
PAPER_TABLE1 = {"design1": (-0.199, -0.088), "design2": (-0.169, -0.090),
                "design3": (-0.168, -0.095)}


def fidelity_table1(rec):
    """bench_fidelity: the paper's Table I designs against the default, per model."""
    models = [("polar", "default model"), ("tilt", "without suction"),
              ("paper", "the paper's flat model")]
    out = ["| design | the paper | " + " | ".join(n for _, n in models) + " |",
           "|" + " --- |" * (len(models) + 2)]
    for design, paper in PAPER_TABLE1.items():
        cells = [f"{paper[0]:+.1%}, {paper[1]:+.1%}"]
        for label, _ in models:
            t = rec["summary"][label]["table1"][design]
            cells.append(f"{t['J1_vs_default']:+.1%}, {t['J2_vs_default']:+.1%}")
        out.append(f"| {design} | " + " | ".join(cells) + " |")
    return "\n".join(out).replace("%", " %") + "\n" + _provenance(rec)


def control_fraction_table(rec):
    """bench_control_fraction: the largest elevon deflection against f_C, per model."""
    fractions = sorted(rec["settings"]["fractions"], reverse=True)
    out = ["| torques, inertias | largest elevon deflection of both optima, f_C = "
           + " / ".join(f"{f:g}" for f in fractions) + " [deg] | J1, J2 against f_C = 0.7, "
           "largest change |", "| --- | --- | --- |"]
    pairs = sorted({(r["model"], r["inertia"]) for r in rec["rows"]},
                   key=lambda mi: (mi[1] != "paper", mi[0] != "paper"))
    for model, inertia in pairs:
        rows = {r["f_C"]: r for r in rec["rows"]
                if r["model"] == model and r["inertia"] == inertia}
        base = rows[0.7]
        dJ1 = max((rows[f]["J1"] / base["J1"] - 1 for f in fractions), key=abs)
        dJ2 = max((rows[f]["J2"] / base["J2"] - 1 for f in fractions), key=abs)
        defl = " / ".join(f"{rows[f]['max_deflection']:.2g}" for f in fractions)
        out.append(f"| `'{model}'`, {inertia} | {defl} | {dJ1:+.2%}, {dJ2:+.2%} |")
    return "\n".join(out).replace("%", " %") + "\n" + _provenance(rec)


def envelope_turns_table(rec):
    """steady_envelope: the default design's level turns per speed."""
    out = ["| speed [m/s] | R at the bank limit [m] | sustained R [m] | its bank [deg] | "
           "limited by |", "| --- | --- | --- | --- | --- |"]
    out += [f"| {r['V']:.1f} | {r['r_bank']:.1f} | {r['r_sustained']:.1f} | {r['bank']:.1f} | "
            f"{r['limit']} |" for r in rec["speeds"]]
    return "\n".join(out) + "\n" + _provenance(rec)


def envelope_climbs_table(rec):
    """steady_envelope: the default design's steepest sustained climb per speed."""
    speeds = rec["speeds"]
    out = ["| speed [m/s] | " + " | ".join(f"{r['V']:.1f}" for r in speeds) + " |",
           "| --- | " + " | ".join("---" for _ in speeds) + " |",
           "| steepest sustained climb [deg] | "
           + " | ".join(f"{r['climb']:.1f}" for r in speeds) + " |"]
    return "\n".join(out) + "\n" + _provenance(rec)


def guesses_table(rec):
    """bench_guesses: summed limit violations of the Fourier start and the envelope starts."""
    sizes = sorted({r["num_breakpoints"] for r in rec["rows"]})  # degree 6: n + 5 functions
    head = "| mission | " + " | ".join(
        f"Fourier, {n + 5} functions | best envelope turn, {n + 5} functions" for n in sizes)
    out = [head + " |", "| --- |" + " --- | --- |" * len(sizes)]
    wins = dict.fromkeys(sizes, 0)
    for mission in dict.fromkeys(r["mission"] for r in rec["rows"]):
        cells = []
        for n in sizes:
            row = [r for r in rec["rows"] if r["mission"] == mission
                   and r["num_breakpoints"] == n][0]
            fourier = row["starts"]["fourier"]
            name, best = min(((k, v) for k, v in row["starts"].items() if k != "fourier"),
                             key=lambda kv: kv[1]["summed"])
            wins[n] += best["summed"] < fourier["summed"]
            cells += [f"{fourier['summed']:.2f} (misses {fourier['target_miss']:.1f} m)",
                      f"{best['summed']:.2f} ({name.split()[-1]})"]
        out.append(f"| {mission} | " + " | ".join(cells) + " |")
    count = len(out) - 2
    out += ["", "The best envelope turn violates less than the Fourier start on "
            + ", ".join(f"{wins[n]} of {count} missions on {n + 5} functions" for n in sizes)
            + " (each limit's largest violation over its range, summed on 401 points; the "
            "target miss in m; bank/alpha fractions of the best turn)."]
    return "\n".join(out) + "\n" + _provenance(rec)


def model_fronts_table(codesign_rec, fronts_rec):
    """The paper-scale run per flat-model variant: front ends and the default design."""
    labels = {"vlm": "`--coefficient-model vlm`", "tilt": "`--leading-edge-suction 0`",
              "paper": "the paper's flat model"}
    runs = [("default", [r for r in codesign_rec["rows"] if r["label"] == "after"][0])]
    runs += [(labels[r["model"]], r) for r in fronts_rec["rows"]]

    def end(d):
        return (f"{d['taper']:.3f}, {d['sweep_le']:.1f} deg, {d['twist_tip']:+.1f} deg: "
                f"{d['J_energy']:.2f} N s, {d['J_time']:.3f} s")
    out = ["| `uas-codesign run` | Pareto designs | energy end (taper, sweep, twist; J1, J2) | "
           "time end | the default design |", "| --- | --- | --- | --- | --- |"]
    for label, r in runs:
        s = r["study"]
        e, t = s["chosen"]["best J_energy"], s["chosen"]["best J_time"]
        out.append(f"| {label} | {s['n_pareto']} | {end(e)} | "
                   f"{'the same' if e == t else end(t)} | {s['default']['J_energy']:.2f} N s, "
                   f"{s['default']['J_time']:.3f} s |")
    return "\n".join(out) + "\n" + _provenance(codesign_rec) + _provenance(fronts_rec)


def setting_comparison(base_recs, other_rec, other_label):
    """A driver setting's bench_mobo record against the defaults' on the same problems.

    ``base_recs``: the defaults' records (a problem is taken from the first that has
    it). Median and range over each record's seeds, and the ratio of the medians over
    the seeds both have (the same DoE for the same seed).
    """
    base = {}
    for rec in base_recs:
        for r in rec["rows"]:
            if "driver" in r:
                base.setdefault(r["problem"], r)
    rows = [r for r in other_rec["rows"] if "driver" in r and r["problem"] in base]
    out = [f"| problem | defaults | {other_label} | {other_label} / defaults, same seeds |",
           "| --- | --- | --- | --- |"]
    losses = 0
    for r in rows:
        mine, theirs = r["driver"]["seeds"], base[r["problem"]]["driver"]["seeds"]
        n = min(len(mine), len(theirs))
        ratio = statistics.median(mine[:n]) / statistics.median(theirs[:n])
        losses += ratio < 1.0
        out.append(f"| {r['problem']} | {_ratio(base[r['problem']], 'driver')} "
                   f"(seeds {_seeds(len(theirs))}) | {_ratio(r, 'driver')} "
                   f"(seeds {_seeds(len(mine))}) | {ratio:.4f} (seeds {_seeds(n)}) |")
    out += ["", f"Below the defaults on {losses} of {len(rows)} problems (the median over "
            "the seeds both have)."]
    return "\n".join(out) + "\n" + "".join(_provenance(rec) for rec in base_recs) + (
        _provenance(other_rec))


def _seeds(n):
    return f"0-{n - 1}" if n > 1 else "0"


def botorch_comparison(driver_rec, *botorch_recs):
    """The driver's record and BoTorch's on the same problems, seeds, DoE and budget.

    Several BoTorch records (different seed counts) may share the table; each row says
    how many seeds it has.
    """
    ours = {r["problem"]: r for r in driver_rec["rows"] if "driver" in r}
    out = ["| problem | MOBO | MOBO on BoTorch's seeds | BoTorch qLogNEHVI | BoTorch seeds | "
           "MOBO / BoTorch (same seeds) | s/it MOBO (wall) | s/it BoTorch (CPU) |",
           "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    wins = total = 0
    for rec in botorch_recs:
        n = rec["settings"]["seeds"]
        for r in rec["rows"]:
            if "botorch" not in r or r["problem"] not in ours:
                continue
            d = ours[r["problem"]]
            theirs_median = r["botorch"]["median"]
            # the driver on the same seeds (the same DoE), the fair pairing
            same = statistics.median(d["driver"]["seeds"][:n])
            ratio = same / theirs_median if theirs_median else float("inf")
            wins += ratio >= 1.0
            total += 1
            out.append(f"| {r['problem']} | {_ratio(d, 'driver')} | {same:.4f} | "
                       f"{_ratio(r, 'botorch')} | {_seeds(n)} | {ratio:.4f} | "
                       f"{d['driver_s_per_it']:.2f} | "
                       f"{r.get('botorch_cpu_s_per_it', r['botorch_s_per_it']):.2f} |")
    out += ["", f"On BoTorch's seeds the driver's median is at least BoTorch's on {wins} of "
            f"{total} problems (driver seeds 0-{driver_rec['settings']['seeds'] - 1}; the "
            "same DoE for the same seed)."]
    return "\n".join(out) + "\n" + _provenance(driver_rec) + "".join(
        _provenance(rec) for rec in botorch_recs)


#: generated page -> (record, renderer); included by the pages that show them
TABLES = {"codesign_time": ("codesign", codesign_table),
          "codesign_results": ("codesign", codesign_results_table),
          "parallel_rounds": ("parallel_codesign", parallel_rounds_table),
          "parallel_batches": ("parallel_batches", parallel_batches_table),
          "trajectory_solves": ("trajectory", trajectory_table),
          "missions_suite": ("missions", missions_table),
          "missions_new": ("missions_new", missions_table),
          "missions_new_per_mission": ("missions_new", missions_per_mission),
          "fidelity_models": ("fidelity", fidelity_table),
          "fidelity_table1": ("fidelity", fidelity_table1),
          "control_fraction": ("control_fraction", control_fraction_table),
          "envelope_turns": ("steady_envelope", envelope_turns_table),
          "model_fronts": (("codesign", "model_fronts"), model_fronts_table),
          "guesses": ("guesses", guesses_table),
          "envelope_climbs": ("steady_envelope", envelope_climbs_table),
          "mobo_test_vs_botorch": (("mobo_test", "mobo_test_botorch",
                                    "mobo_test_botorch_seed0"), botorch_comparison),
          "former_defaults_test": (("mobo_test", "mobo_former_defaults_test"), lambda a, b:
                                   setting_comparison([a], b, "former defaults")),
          "former_defaults_tuning": (("mobo_tuning", "mobo_former_defaults"), lambda a, b:
                                     setting_comparison([a], b, "former defaults")),
          "polish_starts": (("mobo_test", "mobo_tuning", "mobo_polish_starts"),
                            lambda a, b, c: setting_comparison([a, b], c, "polish_starts=5"))}


def register_mobo_tables():
    """Every ``mobo_*.json`` record gets a table ``generated/<record>.md``."""
    for path in sorted(RESULTS.glob("mobo_*.json")):
        TABLES[path.stem] = (path.stem, mobo_table)


def write_tables(generated):
    """Write every registered table into the folder ``generated``."""
    register_mobo_tables()
    for page, (names, render) in TABLES.items():
        names = (names,) if isinstance(names, str) else names
        if all((RESULTS / f"{name}.json").is_file() for name in names):
            (generated / f"{page}.md").write_text(render(*[record(n) for n in names]))
        # else: the page's include fails the build, naming generated/<page>.md


def _set_summary(rec):
    """Problems of a bench_mobo record meeting each target, and the median ratio."""
    rows = [r for r in rec["rows"] if "driver" in r]
    nsga = [r for r in rows if "meets_nsga2_10x" in r]
    ratios = [r["driver"]["median"] / r["nsga2_10x"]["median"] for r in nsga
              if r["nsga2_10x"]["median"] > 0]
    mid = statistics.median(ratios) if ratios else float("nan")
    return dict(n=len(rows), meets=sum(r["meets_nsga2_10x"] for r in nsga),
                below=[r["problem"] for r in nsga if not r["meets_nsga2_10x"]],
                median_ratio=mid, seeds=rec["settings"]["seeds"])


def readme_results():
    """README's main results, from the records (tests/test_docs_records.py checks them)."""
    from uas_codesign_mdao.drivers.problems import TEST_SET, TUNING_SET
    from uas_codesign_mdao.study.report import table1

    rec = record("codesign")
    run = [r for r in rec["rows"] if r["label"] == "after"][0]
    s = run["study"]
    lines = [
        "`uas-codesign run`'s defaults (seed 0, the paper's budget, torque approximation "
        "and mass",
        "properties; two workers on a 2-core machine), as `python3 "
        "benchmarks/bench_codesign.py` runs",
        f"them: {s['n_evaluations']} designs evaluated, {s['n_failed']} failed, "
        f"{s['n_infeasible']} statically unstable; {s['n_pareto']} Pareto designs, "
        f"{s['dominates_default']} dominating",
        f"the default design; {run['total']:.0f} s with the report and figures "
        "(`benchmarks/results/codesign.json`):",
        "", table1(s).rstrip("\n"), "",
        "The MOBO driver at its defaults against NSGA-II with ten times the evaluations "
        "(`python3",
        "benchmarks/bench_mobo.py`, 100 infills; median hypervolume over the seeds; "
        "[docs/mobo.md](docs/mobo.md#how-strong-it-is-on-the-problems-it-was-tuned-on-and-on-others)):",
        "",
        "| problems | seeds | at least NSGA-II 10x, or within 0.1 % of what the DoE allows "
        "| median MOBO / NSGA-II 10x | at least BoTorch qLogNEHVI |",
        "| --- | --- | --- | --- | --- |"]
    for name, label in (("mobo_tuning", "tuning set (the defaults were chosen on them)"),
                        ("mobo_test", "test set (held out)")):
        if not (RESULTS / f"{name}.json").is_file():
            continue
        rec = record(name)
        t = _set_summary(rec)
        below = f" (not: {', '.join(t['below'])})" if t["below"] else ""
        whole = TUNING_SET if name == "mobo_tuning" else TEST_SET
        if t["n"] < len(whole):
            missing = [p for p in whole if p not in {r["problem"] for r in rec["rows"]}]
            label += f"; not run: {', '.join(missing)}"
        versus = "not measured"
        ours = {r["problem"]: r["driver"]["seeds"] for r in rec["rows"] if "driver" in r}
        # every BoTorch record of the set, each against the driver on its own seeds
        theirs = [(r["problem"], r["botorch"]["median"], b["settings"]["seeds"])
                  for path in sorted(RESULTS.glob(f"{name}_botorch*.json"))
                  for b in [record(path.stem)] for r in b["rows"]
                  if "botorch" in r and r["problem"] in ours]
        if theirs:
            lost = [p for p, m, n in theirs if statistics.median(ours[p][:n]) < m]
            counts = sorted({n for _, _, n in theirs})
            versus = (f"{len(theirs) - len(lost)} of {len(theirs)} measured"
                      + (f" (not: {', '.join(lost)})" if lost else "")
                      + f"; {'-'.join(map(str, (counts[0], counts[-1])))} "
                      f"seed{'s' if counts[-1] > 1 else ''}")
        lines.append(f"| {label} | {t['seeds']} | {t['meets']} of {t['n']}{below} | "
                     f"{t['median_ratio']:.4f} | {versus} |")
    return "\n".join(lines) + "\n"
