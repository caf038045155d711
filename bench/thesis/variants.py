"""The studies' case variants, built from the shipped files in cases/ (patched in memory)."""
import copy
import json
import math
import os


REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # bench/thesis/ -> repo
# LIQSPH_CLI: a copy of the binary, so that a rebuild during a long batch does not change it.
CLI = os.environ.get("LIQSPH_CLI") or os.path.join(REPO, "build", "clients", "cli", "liqsph")
G = 9.81

# Default simulated end times (s) of each study, before --end-scale. The thesis's are in
# brackets; every shortening is reported in the output.
END = {
    "gravity": 2.0,          # [5 s]
    "poiseuille": 0.5,       # [case file: 1 s] caps 10, 30 mu_B
    "poiseuille_cap300": 0.5,  # caps 100, 300 mu_B: dt = 3.5e-6, 1.2e-6 s (0.15, 0.44 M steps per 0.5 s)
    "mudflow": 5.0,          # [10 s; arrest by 8 s]  eps = 0.001 run
    "mudflow_variant": 2.0,  # the other XSPH / artificial-viscosity variants
    "lateral": 2.0,          # [12 s] dt = 1e-4 runs
    "lateral_fine": 0.3,     # [12 s] dt = 1e-5 runs (10x the steps per second)
    "thickness": 1.0,        # [until the velocity peaks]
    "pile": 4.0,             # [12 s] the shipped files (they stop early, see the report)
    "pile_c10": 2.0,         # [12 s] c = 10 m/s variant
    "pile_recovery_adaptive": 0.5,  # [12 s] c = 10 m/s, adaptive dt, recovery
}
THESIS_END = {"gravity": 5.0, "poiseuille": 1.0, "poiseuille_cap300": 1.0, "mudflow": 10.0, "mudflow_variant": 10.0,
              "lateral": 12.0, "lateral_fine": 12.0, "thickness": float("nan"), "pile": 12.0,
              "pile_c10": 12.0, "pile_recovery_adaptive": 12.0}


def load_case(name):
    with open(os.path.join(REPO, "cases", name + ".json")) as f:
        return json.load(f)


def set_end(case, end, extra_snapshots=()):
    """Set the end time; keep the snapshot times before it, add the end and extra times."""
    case["numerics"]["end_time"] = end
    snaps = [t for t in case["output"].get("snapshot_times", []) if t < end - 1e-9]
    snaps += [t for t in extra_snapshots if t < end - 1e-9]
    snaps.append(end)
    case["output"]["snapshot_times"] = sorted(set(round(t, 9) for t in snaps))
    return case


def set_xsph_form(case, form):
    """Use XSPH in the given form (position: eq. 4.1 as printed; velocity: Liu & Liu 2003) where
    the variant uses XSPH at all; variants without it are left alone."""
    x = case.get("physics", {}).get("xsph")
    if x is not None:
        x["form"] = form
    return case


def rheology(case):
    mat = next(iter(case["materials"].values()))
    return mat["rheology"]


# ----------------------------------------------------------------------------------------------
# variants
# ----------------------------------------------------------------------------------------------

def variants_gravity(s):
    out = {}
    for key, file in (("viscous", "gravity-flow-viscous"), ("bingham", "gravity-flow-bingham")):
        c = set_end(load_case(file), END["gravity"] * s, extra_snapshots=(0.3,))
        out["gravity-" + key] = c
    return out


POIS_CAPS = (10, 30, 100, 300)


def variants_poiseuille(s):
    out = {}
    for k in POIS_CAPS:
        c = load_case("bingham-poiseuille")
        mu = rheology(c)["plastic_viscosity"]
        rheology(c)["regularisation"] = {"kind": "bilinear", "max_viscosity": k * mu}
        c["numerics"]["time_step"] = {"mode": "adaptive", "viscous": 0.125}
        set_end(c, (END["poiseuille"] if k < 100 else END["poiseuille_cap300"]) * s)
        out["poiseuille-cap%d" % k] = c
    return out


def variants_mudflow(s):
    out = {}
    base = load_case("mudflow-dam-break")
    for eps in (0.001, 0.01, 0.1):
        c = copy.deepcopy(base)
        c["physics"]["xsph"] = {"epsilon": eps, "walls": "include"}
        end = END["mudflow"] if eps == 0.001 else END["mudflow_variant"]
        out["mudflow-xsph%g" % eps] = set_end(c, end * s)
    c = copy.deepcopy(base)
    del c["physics"]["xsph"]
    c["physics"]["artificial_viscosity"] = {"alpha": 0.1, "beta": 0.0}
    out["mudflow-av0.1"] = set_end(c, END["mudflow_variant"] * s)
    return out


# The shipped variant files (cases/generate_variants.py): Cases 1-3 x {no recovery,
# Model 1, Model 2} x {dt = 1e-4 s, dt = 1e-5 s}, each with the caps its dt carries.
LAT_CASES = tuple("case%d%s" % (n, m) for n in (1, 2, 3) for m in ("", "-model1", "-model2"))


def variants_lateral(s):
    out = {}
    for key in LAT_CASES:
        for fine in (False, True):
            dt = "dt1e-5" if fine else "dt1e-4"
            c = load_case("lateral-spreading/lateral-spreading-%s-%s" % (key, dt))
            if fine:
                set_end(c, END["lateral_fine"] * s)
                c["output"]["probe_interval"] = 0.01
            else:
                set_end(c, END["lateral"] * s)
            out["lat-%s-%s" % (key, dt)] = c
    return out


THICK_H = (0.16, 0.25, 0.33, 0.42, 0.50)
THICK_S = (3, 5)


def thickness_rows(H):
    return int(math.floor(H / 0.02 + 0.5 + 1e-9))


def variants_thickness(s):
    out = {}
    for S in THICK_S:
        for H in THICK_H:
            rows = thickness_rows(H)
            h = rows * 0.02
            c = load_case("lateral-spreading-case1")
            c["name"] = "thickness-H%d-S%d" % (round(H * 100), S)
            c["description"] = ("Thesis 4.4: lateral-spreading-case1 with a %.2f m layer (%d rows), "
                                "slope %d %%, eta = 1 Pa s, tau_min from eq. 4.1 at mid-depth." % (h, rows, S))
            c["bodies"][0]["box"]["max"][1] = h
            c["bodies"][1]["polyline"]["points"] = [[0, h + 0.2], [0, 0], [3.0, 0], [3.0, h + 0.2]]
            c["domain"]["max"][1] = h + 0.3
            c["physics"]["slope"]["gradient_percent"] = S
            r = rheology(c)
            r["plastic_viscosity"] = 1.0
            r["yield_stress"] = {"slope_gradient": S / 100.0, "unit_weight": 18000, "thickness": h / 2}
            c["probes"] = [
                {"name": "surface", "type": "particle", "position": [1.5, h - 0.01],
                 "fields": ["velocity", "displacement"]},
                {"name": "section", "type": "line", "from": [1.5, 0.01], "to": [1.5, h - 0.01],
                 "samples": rows, "fields": ["velocity"]}]
            c["site"] = {"liquefied_thickness": h, "probe": "surface"}
            c["output"]["probe_interval"] = 0.02
            c["output"]["snapshot_times"] = []
            set_end(c, END["thickness"] * s)
            out["thick-H%d-S%d" % (round(H * 100), S)] = c
    return out


def variants_pile(s):
    out = {}
    for key, file in (("norecovery", "pile-flow"), ("recovery", "pile-flow-recovery")):
        out["pile-" + key] = set_end(load_case(file), END["pile"] * s)
    # The shipped cases stop early (see the report): c = 1 m/s is passed by the accelerating flow
    # (density monitor), and the recovery law's eta_y = B gamma + C grows past the cap that the
    # fixed dt carries (viscous monitor). Variants that run: c = 10 m/s; adaptive dt for recovery.
    c = set_end(load_case("pile-flow"), END["pile_c10"] * s, extra_snapshots=(0.5,))
    next(iter(c["materials"].values()))["sound_speed"] = 10.0
    out["pile-norecovery-c10"] = c
    c = set_end(load_case("pile-flow-recovery"), END["pile_recovery_adaptive"] * s, extra_snapshots=(0.5,))
    next(iter(c["materials"].values()))["sound_speed"] = 10.0
    c["numerics"]["time_step"] = {"mode": "adaptive"}
    out["pile-recovery-c10-adaptive"] = c
    return out


STUDIES = {
    "gravity": variants_gravity,
    "poiseuille": variants_poiseuille,
    "mudflow": variants_mudflow,
    "lateral": variants_lateral,
    "thickness": variants_thickness,
    "pile": variants_pile,
}


