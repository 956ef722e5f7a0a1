#!/usr/bin/python3
"""Plots a tkasim optimisation: objective per evaluation and best so far, the constraints, the
design variables over the evaluations, and each target profile against the one achieved.

    plot_optimization.py OPT.h5 [-o OUT.png] [--force-unit BW|N]

Reads the layout of results/README.md, "Optimisations" (/evaluations, /optimization, the
best design's run under /runs/<best_id>). Failed evaluations are marked × at the top of the
objective panel; infeasible ones are hollow. Default output: <file stem>_optimization.png next
to the input file.
"""

import argparse
import sys
import os

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in scripts/

import tkasim_plot as tp
from tkasim_plot import plt
from tkasim_results import (BW_LABEL, ResultsFile, TkasimError, attrs_dict, format_value,
                            run_main, short_key, table_columns, to_str)

EVAL_FIELDS = ("index", "hash", "status", "message", "objective", "best_so_far", "feasible",
               "wall_time_s", "id")
BEST = "#e6a100"


def read_table(h5, path):
    if path not in h5:
        return None
    return table_columns(h5[path])


class Optimization:
    def __init__(self, rf):
        h5 = rf.h5
        if "evaluations" not in h5:
            raise TkasimError(f"{rf.path} is a tkasim results file of kind '{rf.kind}' without "
                              "/evaluations: not an optimisation (see "
                              "results/README.md, Optimisations)")
        self.ev = table_columns(h5["evaluations"])
        self.n = len(self.ev["objective"]) if "objective" in self.ev else 0
        if self.n == 0:
            raise TkasimError(f"{rf.path}: /evaluations is empty (no evaluation finished yet)")
        og = h5.get("optimization")
        self.attrs = attrs_dict(og) if og is not None else {}
        vt = read_table(h5, "optimization/variables")
        if vt is not None:
            self.variables = list(vt["name"])
            self.bounds = {n: (float(vt["lower"][i]) if "lower" in vt else np.nan,
                               float(vt["upper"][i]) if "upper" in vt else np.nan,
                               float(vt["initial"][i]) if "initial" in vt else np.nan,
                               to_str(vt["unit"][i]) if "unit" in vt else "")
                           for i, n in enumerate(self.variables)}
        else:
            self.variables = [k for k in self.ev if k not in EVAL_FIELDS
                              and not k.startswith(("term.", "constraint."))]
            self.bounds = {n: (np.nan, np.nan, np.nan, "") for n in self.variables}
        self.terms = [k[5:] for k in self.ev if k.startswith("term.")]
        ct = read_table(h5, "optimization/constraints")
        self.constraints = {}
        for k in self.ev:
            if k.startswith("constraint."):
                name = k[len("constraint."):]
                info = {"sense": "<=", "limit": np.nan, "unit": "", "description": ""}
                if ct is not None and name in list(ct["name"]):
                    i = list(ct["name"]).index(name)
                    for f in info:
                        if f in ct:
                            v = ct[f][i]
                            info[f] = float(v) if f == "limit" else to_str(v)
                self.constraints[name] = info
        self.targets = []
        tg = h5.get("optimization/target")
        if tg is not None:
            for name in tg:
                g = tg[name]
                if "flexion" not in g or "value" not in g:
                    continue
                a = attrs_dict(g)
                t = {"name": name, "flexion": np.asarray(g["flexion"][()], float),
                     "value": np.asarray(g["value"][()], float),
                     "channel": a.get("channel", name),
                     "unit": a.get("unit", "") or to_str(g["value"].attrs.get("unit", "")),
                     "description": a.get("description", ""),
                     "relative_to": float(a.get("relative_to_flexion_deg", np.nan))}
                for band in ("lower", "upper"):
                    if band in g:
                        t[band] = np.asarray(g[band][()], float)
                self.targets.append(t)
        tt = read_table(h5, "optimization/terms")
        if tt is not None and "target" in tt:  # targets in the order of the objective's terms
            order = [to_str(x) for x in tt["target"]]
            self.targets.sort(key=lambda t: order.index(t["name"]) if t["name"] in order
                              else len(order))
        self.index = np.asarray(self.ev.get("index", np.arange(self.n)), dtype=float)
        self.objective = np.asarray(self.ev["objective"], dtype=float)
        self.status = np.array(self.ev.get("status", ["completed"] * self.n), dtype=object)
        self.completed = self.status == "completed"
        if "feasible" in self.ev:
            self.feasible = np.asarray(self.ev["feasible"]).astype(bool) & self.completed
        else:
            self.feasible = self.completed.copy()
        if "best_so_far" in self.ev:
            self.best_so_far = np.asarray(self.ev["best_so_far"], dtype=float)
        else:
            obj = np.where(self.feasible, self.objective, np.inf)
            self.best_so_far = np.minimum.accumulate(obj)
            self.best_so_far[~np.isfinite(self.best_so_far)] = np.nan
        bi = self.attrs.get("best_index")
        if bi is None or bi < 0:
            cand = np.where(self.feasible & np.isfinite(self.objective))[0]
            bi = int(cand[np.argmin(self.objective[cand])]) if cand.size else -1
        self.best_index = int(bi)
        self.best_id = self.attrs.get("best_id", "")
        self.initial_id = self.attrs.get("initial_id", "")


def plot_objective(ax, opt, rf):
    x, y = opt.index, opt.objective
    ok = opt.completed & np.isfinite(y)
    body = y[ok]
    failed = ~ok
    ax.set_title("Objective per evaluation")
    ax.set_xlabel("Evaluation")
    ax.set_ylabel("Objective (minimised)")
    if opt.attrs.get("objective"):
        ax.set_title(f"Objective per evaluation:  {opt.attrs['objective']}", fontsize=9.5)
    use_log = body.size > 0 and np.all(body > 0) and body.max() / body.min() > 30
    if use_log:
        ax.set_yscale("log")
    feas = ok & opt.feasible
    infeas = ok & ~opt.feasible
    ax.plot(x[feas], y[feas], "o", ms=4.5, color="#1f5fb4", label="feasible", zorder=3)
    if infeas.any():
        ax.plot(x[infeas], y[infeas], "o", ms=4.5, mfc="none", mec="#d6402b",
                label="infeasible (constraint violated)", zorder=3)
    ax.step(x, opt.best_so_far, where="post", color="black", lw=1.8, label="best so far")
    if body.size:
        lo, hi = body.min(), body.max()
        if use_log:
            ax.set_ylim(lo / 1.5, hi * 1.8)
            top = hi * 1.5
        else:
            span = hi - lo if hi > lo else max(abs(hi), 1.0)
            ax.set_ylim(lo - 0.06 * span, hi + 0.15 * span)
            top = hi + 0.10 * span
        if failed.any():
            ax.plot(x[failed], np.full(failed.sum(), top), "x", color=tp.STOP, ms=7, mew=2,
                    label=f"run failed ({failed.sum()})", clip_on=False, zorder=4)
    if 0 <= opt.best_index < opt.n:
        i = opt.best_index
        ax.plot([x[i]], [y[i]], "*", ms=15, color=BEST, mec="black", mew=0.6, zorder=5,
                label=f"best: #{i}, {y[i]:.4g}")
    # the objective terms, thin
    for k, name in enumerate(opt.terms):
        v = np.asarray(opt.ev["term." + name], dtype=float)
        if np.any(np.isfinite(v)) and not (use_log and np.any(v[np.isfinite(v)] <= 0)):
            ax.plot(x, v, "-", lw=0.9, alpha=0.6, color=plt.get_cmap("Set2")(k % 8),
                    label=f"term {name}")
    ax.legend(loc="upper right", fontsize=8, ncol=2)


def plot_constraint(ax, opt, name):
    info = opt.constraints[name]
    v = np.asarray(opt.ev["constraint." + name], dtype=float)
    x = opt.index
    ax.set_title(f"Constraint: {name}")
    unit = info["unit"]
    ax.set_ylabel(tp.y_label(info.get("description") or name, unit))
    ax.set_xlabel("Evaluation")
    lim = info["limit"]
    sense = info["sense"]
    if np.isfinite(lim):
        bad = (v > lim) if sense == "<=" else (v < lim)
    else:
        bad = np.zeros(v.shape, bool)
    ax.plot(x[~bad], v[~bad], "o", ms=4, color="#1f5fb4", label="satisfied")
    if bad.any():
        ax.plot(x[bad], v[bad], "o", ms=4, mfc="none", mec="#d6402b", label="violated")
    if np.isfinite(lim):
        ax.axhline(lim, color=tp.STOP, ls="--", lw=1.2, label=f"limit {sense} {lim:g} {unit}")
    if 0 <= opt.best_index < opt.n:
        ax.plot([x[opt.best_index]], [v[opt.best_index]], "*", ms=13, color=BEST, mec="black",
                mew=0.6, label="best")
    ax.legend(loc="best", fontsize=8)


def plot_variable(ax, opt, name, all_names):
    lo, hi, x0, unit = opt.bounds[name]
    v = np.asarray(opt.ev[name], dtype=float)
    x = opt.index
    ax.set_title(short_key(name, all_names))
    ax.set_xlabel("Evaluation")
    ax.set_ylabel(tp.y_label(short_key(name, all_names), unit))
    ax.plot(x, v, "-", color="#999999", lw=0.8, zorder=1)
    ok = opt.completed
    ax.plot(x[ok], v[ok], "o", ms=3.5, color="#1f5fb4", zorder=2)
    if (~ok).any():
        ax.plot(x[~ok], v[~ok], "x", ms=6, mew=1.6, color=tp.STOP, zorder=2, label="run failed")
    if np.isfinite(lo) and np.isfinite(hi):
        ax.axhspan(lo, hi, color="#1f5fb4", alpha=0.05, lw=0)
        for b in (lo, hi):
            ax.axhline(b, color="#555555", ls=":", lw=1.0)
        pad = 0.05 * (hi - lo)
        ax.set_ylim(lo - pad, hi + pad)
    if np.isfinite(x0):
        ax.axhline(x0, color="#888888", ls="--", lw=1.0, label=f"initial {format_value(x0)}")
    if 0 <= opt.best_index < opt.n:
        b = v[opt.best_index]
        ax.plot([x[opt.best_index]], [b], "*", ms=13, color=BEST, mec="black", mew=0.6,
                zorder=4, label=f"best {b:.3g}")
    ax.legend(loc="best", fontsize=7.5)


def plot_target(ax, opt, rf, t, force_unit):
    ax.set_title(f"Target: {t['channel']}")
    ax.set_xlabel("Knee flexion (deg)")
    unit = t["unit"]
    wants_bw = unit in (BW_LABEL, "xBW", "BW")
    if "lower" in t and "upper" in t:
        ax.fill_between(t["flexion"], t["lower"], t["upper"], color="#555555", alpha=0.12,
                        lw=0, label="target band")
    ax.plot(t["flexion"], t["value"], "--", color="black", lw=2.0, marker="o", ms=3,
            label="target")
    shown_unit = unit
    for cid, colour, label in ((opt.initial_id, "#999999", "initial design"),
                               (opt.best_id, BEST, "best design")):
        if not cid:
            continue
        try:
            case = rf.case(cid)
        except TkasimError:
            continue
        fl, y = case.values("flexion"), case.series(t["channel"])
        if fl is None or y is None:
            tp.note(ax, f"{cid}: no channel {t['channel']}", loc="br")
            continue
        vals = y.values
        if np.isfinite(t.get("relative_to", np.nan)):  # a profile relative to one flexion angle
            ok = np.isfinite(fl) & np.isfinite(vals)
            if ok.any():
                nearest = np.argmin(np.abs(np.where(ok, fl, np.inf) - t["relative_to"]))
                vals = vals - vals[nearest]
        if wants_bw and y.unit == "N":
            vals = vals / case.body_weight_N if case.body_weight_N else vals
        elif not unit:
            shown_unit = y.unit
        tail = tp.tail_mask(case)
        tp.plot_line(ax, fl, vals, tail=tail, color=colour, lw=2.2 if "best" in label else 1.5,
                     label=f"{label} ({cid})")
    ax.set_ylabel(tp.y_label(t["channel"], tp.force_unit(shown_unit)))
    if t["channel"].endswith(("_ap", "rotation")):
        ax.axhline(0.0, color="#999999", lw=0.8, zorder=0)
    ax.legend(loc="best", fontsize=8)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 2)[2])
    ap.add_argument("file", metavar="OPT.h5", help="tkasim optimisation results file")
    ap.add_argument("-o", "--output", default=None, metavar="OUT.png")
    ap.add_argument("--force-unit", choices=["BW", "N"], default="BW")
    args = ap.parse_args()
    tp.setup_style()

    with ResultsFile(args.file) as rf:
        opt = Optimization(rf)
        out = args.output or os.path.join(os.path.dirname(os.path.abspath(rf.path)),
                                          f"{rf.stem}_optimization.png")
        nvar, ntar = len(opt.variables), len(opt.targets)
        ncols = 3
        var_rows = int(np.ceil(nvar / ncols)) if nvar else 0
        tar_rows = int(np.ceil(ntar / ncols)) if ntar else 0
        heights = [1.35] + [1.0] * var_rows + [1.15] * tar_rows
        fig = plt.figure(figsize=(15, 3.9 * sum(heights) + 1.0))
        gs = fig.add_gridspec(len(heights), ncols, height_ratios=heights)
        cons = list(opt.constraints)
        if cons:
            plot_objective(fig.add_subplot(gs[0, :2]), opt, rf)
            plot_constraint(fig.add_subplot(gs[0, 2]), opt, cons[0])
        else:
            plot_objective(fig.add_subplot(gs[0, :]), opt, rf)
        for i, name in enumerate(opt.variables):
            plot_variable(fig.add_subplot(gs[1 + i // ncols, i % ncols]), opt, name,
                          opt.variables)
        for i, t in enumerate(opt.targets):
            plot_target(fig.add_subplot(gs[1 + var_rows + i // ncols, i % ncols]), opt, rf, t,
                        args.force_unit)
        a = opt.attrs
        fig.suptitle(f"{rf.name}: optimisation", fontsize=14, fontweight="bold", y=0.998)
        feas = int(opt.feasible.sum())
        bits = [a.get("algorithm", "algorithm ?"), f"seed {a.get('seed', '?')}",
                f"{opt.n} evaluations ({feas} feasible, {int((~opt.completed).sum())} failed)"]
        if a.get("stop_reason"):
            bits.append(f"stopped: {a['stop_reason']}")
        elif not rf.finished:
            bits.append("still running or killed")
        if 0 <= opt.best_index < opt.n:
            bits.append(f"best #{opt.best_index} = {opt.objective[opt.best_index]:.4g}")
        if len(cons) > 1:
            bits.append(f"{len(cons) - 1} more constraint(s) not drawn")
        fig.text(0.5, 0.978, "   ·   ".join(bits), ha="center", va="top", fontsize=9.5,
                 color="#444444")
        tp.provenance_footer(fig, rf)
        fig.tight_layout(rect=(0, 0.01, 1, 0.968))
        tp.save(fig, out)
        print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    run_main(main)
