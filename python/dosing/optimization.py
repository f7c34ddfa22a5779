"""Design optimisation and sensitivity from Python, as ``dosesim optimize`` and ``dosesim report`` do them
(docs/dosesim.md, "Optimisation"): the same figures, the same expression grammar (dosing.expr), the same
feasibility (the design runs every cycle, without cavitation or a stall, and meets every requirement), the
same plan (a Latin-hypercube sample, then COBYLA from its best points and restarts while budget is left),
here on scipy.optimize; and the same elasticities and rank correlations of a study.
"""
import dataclasses
import math

from . import expr as _expr
from .errors import DoseError, StallError
from .model import Cycle, Model, _CYCLE_FIELDS, param_info

# The figures an expression may use: dose_cycle_t's, then the derived ones (cli/criterion.c).
FIGURES = tuple(name for name in _CYCLE_FIELDS if name != "flags")
DERIVED = ("dose_error", "productivity", "dose_spread", "cavitation", "stalled")
NAMES = FIGURES + DERIVED
_COUNTERS = ("nsteps", "nrejected", "nfev", "nevents", "njac", "ndecomp")
_STEER_INSIDE = 1e-4  # as cli/cmd_optimize.c: keep the local search just inside active requirements
_MAX_STARTS, _MAX_ROUNDS = 4, 8


def figure_values(cycles, failed=False, target_dose=None):
    """{name: value} of NAMES for a run (its cycles in order; the figures are the last one's)."""
    values = dict.fromkeys(NAMES, math.nan)
    if not cycles:
        return values
    last = cycles[-1]
    for name in FIGURES:
        values[name] = float(getattr(last, name))
    flags = 0
    for c in cycles:
        flags |= c.flags
    v = last.v_delivered
    values["dose_error"] = abs(v - target_dose) / target_dose if target_dose else math.nan
    values["productivity"] = v / last.duration if last.duration > 0 else math.nan
    if len(cycles) >= 2:
        vs = [c.v_delivered for c in cycles]
        values["dose_spread"] = (max(vs) - min(vs)) / (sum(vs) / len(vs))
    values["cavitation"] = 1.0 if flags & 2 else 0.0
    values["stalled"] = 1.0 if flags & 1 else 0.0
    return values


def _check_derived(e, text, target_dose, cycles):
    at = e.uses("dose_error")
    if at and not target_dose:
        raise ValueError("'%s': column %d: dose_error needs target_dose (the dose aimed at, m^3)" % (text, at))
    at = e.uses("dose_spread")
    if at and cycles < 2:
        raise ValueError("'%s': column %d: dose_spread needs cycles >= 2 (it compares the cycles run)" % (text, at))


def _base_of(base):
    """(drive, {name: value}) of a drive name, a Model or a dict of parameters (with an optional "drive")."""
    if isinstance(base, Model):
        return base.drive, base.as_dict()
    if isinstance(base, str):
        return base, {}
    params = dict(base)
    return params.pop("drive", "hydraulic"), params


def _ranges(vary):
    out = []
    for name, spec in vary.items():
        log = len(spec) == 3 and spec[2] == "log"
        if len(spec) not in (2, 3) or (len(spec) == 3 and not log):
            raise ValueError("vary[%r]: expected (lo, hi) or (lo, hi, 'log')" % name)
        lo, hi = float(spec[0]), float(spec[1])
        info = param_info(name)  # raises UnknownParameterError
        if info.kind != "real":
            raise ValueError("vary[%r]: %s is %s; optimize varies real parameters only" % (name, name, info.kind))
        if not lo < hi:
            raise ValueError("vary[%r]: lo must be below hi" % name)
        if log and not lo > 0:
            raise ValueError("vary[%r]: a logarithmic range needs lo > 0" % name)
        out.append((name, lo, hi, log))
    if not out:
        raise ValueError("optimize needs at least one parameter to vary")
    return out


def _value_at(r, u):
    name, lo, hi, log = r
    if u <= 0.0:
        return lo
    if u >= 1.0:
        return hi
    v = math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo))) if log else lo + u * (hi - lo)
    return min(max(v, lo), hi)


def search_plan(dim, budget):
    """(sample size, starts) for a budget, as cli/search.c plans them."""
    n0 = max(budget // 3, dim + 1)
    n0 = max(min(n0, budget - 1), 1)
    rest = budget - n0
    starts = min(max(rest // (10 * (dim + 1)), 1), _MAX_STARTS)
    return n0, (starts if rest > 0 else 0)


@dataclasses.dataclass
class OptimizeResult:
    """What dosing.optimize found. ``params`` and ``cycle`` are those of the best feasible design, or of the
    one nearest to feasible when ``feasible`` is False; ``log`` has one row an evaluation."""
    params: dict
    cycle: Cycle
    cycles: list
    criterion: float
    feasible: bool
    on_bound: list
    nevals: int
    log: object  # a pandas DataFrame (a list of dicts where pandas is absent)
    message: str


class _BudgetUsed(Exception):
    pass


class _Problem:
    def __init__(self, drive, base, ranges, criterion, requirements, target_dose, cycles):
        self.drive, self.base, self.ranges = drive, base, ranges
        self.criterion, self.requirements = criterion, requirements
        self.target_dose, self.ncycles = target_dose, cycles
        m = Model(drive, params=base)
        self.vapor = m["liquid.vapor_pressure"]
        m.close()
        self.rows, self.points = [], []

    def run(self, params):
        """(cycles, status, message) of the design base + params."""
        try:
            m = Model(self.drive, params=self.base)
        except DoseError as e:
            return [], "invalid", str(e)
        try:
            for name, value in params.items():
                m[name] = value
            m.validate()
        except DoseError as e:
            m.close()
            return [], "invalid", str(e)
        cycles = []
        try:
            for k in range(self.ncycles):
                try:
                    cycles.append(m.run_cycle())
                except StallError as e:
                    cycles.append(e.cycle)
                    return cycles, "stalled", "cycle %d: %s" % (k + 1, e)
                except DoseError as e:
                    return cycles, "failed", "cycle %d: %s" % (k + 1, e)
            return cycles, "ok", ""
        finally:
            m.close()

    def evaluate(self, u, phase):
        params = {r[0]: _value_at(r, x) for r, x in zip(self.ranges, u)}
        cycles, status, message = self.run(params)
        values = figure_values(cycles, status != "ok", self.target_dose)
        ran = status == "ok"
        clean = ran and values["cavitation"] == 0 and values["stalled"] == 0
        crit = self.criterion(values) if ran else math.nan
        margins = [req.margin(values) for req in self.requirements]
        met = all(req.met(mg) for req, mg in zip(self.requirements, margins))
        feasible = clean and met and math.isfinite(crit)
        steer, violation = [], 0.0 if ran else math.inf
        for req, mg in zip(self.requirements, margins):
            limit = req.rhs(values) if ran else math.nan
            scale = abs(limit) if math.isfinite(limit) and limit != 0 else 1.0
            g = mg / scale - _STEER_INSIDE if ran and math.isfinite(mg) else -1.0
            steer.append(g)
            violation += max(0.0, -g)
        if ran and values["stalled"] == 0:
            cav = (values["p_disp_min"] - self.vapor) / 1e5 - 10 * _STEER_INSIDE
            if values["cavitation"] and cav >= 0:
                cav = -1e-3
        else:
            cav = -1.0
        steer.append(cav)
        if not clean:
            violation += 1.0 + max(0.0, -cav)
        index = len(self.rows)
        row = {"index": index, "phase": phase, **params, "status": status, "message": message, "cycles": len(cycles)
               if ran else max(len(cycles) - 1, 0), "flags": cycles[-1].flags if cycles else None}
        row.update({name: values[name] if cycles else math.nan for name in FIGURES})
        for name in ("dose_error", "productivity", "dose_spread"):
            row[name] = values[name]
        row["criterion"] = crit
        for req, mg in zip(self.requirements, margins):
            row[req.text] = mg
        row["feasible"] = int(feasible)
        self.rows.append(row)
        self.points.append({"u": list(u), "criterion": crit, "feasible": feasible, "violation": violation,
                            "steer": steer, "cycles": cycles, "params": params})
        return index

    def better(self, a, b):
        p, q = self.points[a], self.points[b]
        if p["feasible"] != q["feasible"]:
            return p["feasible"]
        key = "criterion" if p["feasible"] else "violation"
        if p[key] != q[key]:
            return p[key] < q[key]
        return a < b


def optimize(base="hydraulic", vary=None, minimize=None, subject_to=(), require=None, target_dose=None, cycles=3,
             budget=300, seed=1):
    """Search the design of least criterion that is feasible.

    base: a drive name, a Model or a dict of parameters (with an optional "drive"); vary: {name: (lo, hi)} or
    (lo, hi, "log"); minimize: an expression over the figures (dosing.optimize.NAMES, SI units);
    subject_to: constraints "EXPR <= EXPR" (>=, <, >); require: a file of them, one a line (# comments);
    target_dose: m^3, for dose_error; cycles: cycles per design (figures of the last; dose_spread over all);
    budget: evaluations; seed: of the Latin-hypercube sample. Returns an OptimizeResult.
    """
    import numpy as np
    from scipy.optimize import minimize as scipy_minimize
    from scipy.stats import qmc

    drive, params = _base_of(base)
    ranges = _ranges(vary or {})
    if minimize is None:
        raise ValueError("optimize needs minimize=EXPR (e.g. 'dose_error' with target_dose=6e-6)")
    criterion = _expr.parse(minimize, NAMES)
    _check_derived(criterion, minimize, target_dose, cycles)
    texts = list(subject_to)
    if require is not None:
        with open(require, encoding="utf-8") as f:
            texts += [line.split("#")[0].strip() for line in f if line.split("#")[0].strip()]
    requirements = []
    for text in texts:
        c = _expr.parse_constraint(text, NAMES)
        _check_derived(c.lhs, text, target_dose, cycles)
        _check_derived(c.rhs, text, target_dose, cycles)
        requirements.append(c)
    if budget < 2:
        raise ValueError("budget must be 2 or more")
    p = _Problem(drive, params, ranges, criterion, requirements, target_dose, cycles)
    dim = len(ranges)
    n0, per_round = search_plan(dim, budget)
    for u in qmc.LatinHypercube(d=dim, seed=seed).random(n0):
        p.evaluate(list(u), 0)
    finite = [pt["criterion"] for pt in p.points if math.isfinite(pt["criterion"])]
    fill = max(finite) + abs(max(finite)) + 1.0 if finite else 1.0
    step = min(max(0.5 * n0 ** (-1.0 / dim), 1e-3), 0.25)
    is_start, number = set(), 0
    for round_ in range(_MAX_ROUNDS):
        left = budget - len(p.rows)
        if per_round == 0 or left < (1 if round_ == 0 else 2 * (dim + 1)):
            break
        starts = []
        for _ in range(per_round):
            pick = None
            for i in range(len(p.points)):
                if i not in is_start and (pick is None or p.better(i, pick)):
                    pick = i
            if pick is None:
                break
            is_start.add(pick)
            starts.append(pick)
        for k, start in enumerate(starts):
            share = left // len(starts) + (1 if k < left % len(starts) else 0)
            number += 1
            used, cache = [0], {}

            def at(x, number=number, share=share, used=used, cache=cache):
                u = tuple(float(min(max(v, 0.0), 1.0)) for v in x)
                if u not in cache:
                    if used[0] >= share:
                        raise _BudgetUsed()
                    used[0] += 1
                    cache[u] = p.evaluate(list(u), number)
                return p.points[cache[u]]

            def objective(x, at=at):
                c = at(x)["criterion"]
                return c if math.isfinite(c) else fill

            constraints = [{"type": "ineq", "fun": (lambda x, k=k_, at=at: at(x)["steer"][k])}
                           for k_ in range(len(requirements) + 1)]
            constraints += [{"type": "ineq", "fun": (lambda x, j=j: x[j])} for j in range(dim)]
            constraints += [{"type": "ineq", "fun": (lambda x, j=j: 1.0 - x[j])} for j in range(dim)]
            try:
                scipy_minimize(objective, np.array(p.points[start]["u"]), method="COBYLA", constraints=constraints,
                               options={"rhobeg": step, "maxiter": share, "tol": 1e-12, "catol": 0.0})
            except _BudgetUsed:
                pass
    best = None
    for i in range(len(p.points)):
        if best is None or p.better(i, best):
            best = i
    pt = p.points[best]
    feasible = pt["feasible"]
    on_bound = [r[0] for r, u in zip(ranges, pt["u"]) if feasible and (u <= 1e-6 or u >= 1 - 1e-6)]
    message = ("best of %d evaluations" % len(p.rows) if feasible
               else "no feasible design in %d evaluations; the nearest to feasible is returned" % len(p.rows))
    try:
        import pandas
        log = pandas.DataFrame(p.rows)
    except ImportError:
        log = p.rows
    return OptimizeResult(params=dict(pt["params"]), cycle=pt["cycles"][-1] if pt["cycles"] else None,
                          cycles=pt["cycles"], criterion=pt["criterion"], feasible=feasible, on_bound=on_bound,
                          nevals=len(p.rows), log=log, message=message)


def _is_parameter(name):
    try:
        param_info(name)
        return True
    except Exception:  # UnknownParameterError, or a column that is no name at all
        return False


def sensitivity(df, params=None):
    """Elasticities and rank correlations of a study (a DataFrame of one row a design: a sweep's, an
    optimisation log, or a CSV of one read with pandas), as ``dosesim report`` computes them.

    Returns a DataFrame, a row per figure that varies, columns ("elasticity", PARAM) -- (dy/y)/(dx/x) at the
    study's centre, from a linear regression on the designs nearest it (the grid's centre point and its axis
    neighbours for a grid) -- and ("rank", PARAM), Spearman's rho over every design that ran."""
    import numpy as np
    import pandas

    if "productivity" not in df.columns and {"v_delivered", "duration"} <= set(df.columns):
        df = df.assign(productivity=df["v_delivered"] / df["duration"])  # as dosesim report derives it
    if params is None:
        params = [c for c in df.columns if _is_parameter(c) and df[c].nunique() > 1]
    ok = df[df["status"] == "ok"] if "status" in df.columns else df
    figures = [c for c in list(NAMES) + ["criterion"] if c in df.columns and c not in _COUNTERS + ("t_start",)
               and c not in ("cavitation", "stalled")]
    figures = [c for c in figures if pandas.to_numeric(ok[c], errors="coerce").dropna().nunique() > 1]
    x = df[params].to_numpy(float)
    lo, hi = x.min(axis=0), x.max(axis=0)
    centre, half = (lo + hi) / 2, (hi - lo) / 2
    distinct = [np.unique(x[:, j]) for j in range(len(params))]
    grid = len(df) >= 3 and np.prod([len(d) for d in distinct]) == len(df)
    xo = ok[params].to_numpy(float)
    if grid:
        centre = np.array([d[len(d) // 2] for d in distinct])
        near = []
        for i, row in enumerate(xo):
            off = [j for j in range(len(params)) if row[j] != centre[j]]
            if not off or (len(off) == 1 and _adjacent(distinct[off[0]], centre[off[0]], row[off[0]])):
                near.append(i)
    else:
        z = np.where(half > 0, (xo - centre) / np.where(half > 0, half, 1), 0.0)
        d2 = (z ** 2).sum(axis=1)
        want = min(max(len(xo) // 4, 2 * (len(params) + 1)), len(xo))
        near = sorted(range(len(xo)), key=lambda i: (d2[i], i))[:want]
    rows = {}
    for fig in figures:
        y = pandas.to_numeric(ok[fig], errors="coerce").to_numpy(float)
        idx = [i for i in near if math.isfinite(y[i])]
        e = [math.nan] * len(params)
        if len(idx) >= len(params) + 1:
            z = np.column_stack([np.ones(len(idx))] + [(xo[idx, j] - centre[j]) / half[j] if half[j] > 0
                                                        else np.zeros(len(idx)) for j in range(len(params))])
            b, *_ = np.linalg.lstsq(z, y[idx], rcond=None)
            if b[0] != 0:
                e = [b[j + 1] / half[j] * centre[j] / b[0] if half[j] > 0 else math.nan for j in range(len(params))]
        finite = np.isfinite(y)
        ranks = []
        for j in range(len(params)):
            if finite.sum() < 3:
                ranks.append(math.nan)
                continue
            rx = pandas.Series(xo[finite, j]).rank().to_numpy()
            ry = pandas.Series(y[finite]).rank().to_numpy()
            ranks.append(float(np.corrcoef(rx, ry)[0, 1]) if rx.std() > 0 and ry.std() > 0 else math.nan)
        rows[fig] = e + ranks
    columns = pandas.MultiIndex.from_tuples([("elasticity", p_) for p_ in params] + [("rank", p_) for p_ in params])
    return pandas.DataFrame.from_dict(rows, orient="index", columns=columns)


def _adjacent(values, centre, x):
    """Whether x is the value next to centre among the sorted distinct values of a grid axis."""
    k = list(values).index(centre)
    return (k > 0 and x == values[k - 1]) or (k + 1 < len(values) and x == values[k + 1])
