"""One markdown section per study: our figures beside the thesis's."""
import math

import numpy as np

from thesis.results import fmt, pct_err, speed, table  # noqa: F401
from thesis.variants import *  # noqa: F401,F403  (the studies' constants: END, THESIS_END, POIS_CAPS, ...)


def shortened(key, runs, scale):
    ends = sorted(set(round(r.case["numerics"]["end_time"], 6) for r in runs.values()))
    te = THESIS_END[key]
    return "simulated to t = %s s%s" % (", ".join("%g" % e for e in ends),
                                         "" if not math.isfinite(te) else " (thesis: %g s)" % te)


def surface_heights(r, dx=0.02):
    t, g = r.last_snap()
    m = r.fluid_mask(g)
    p = g["position"][()][m]
    bins = np.floor(p[:, 0] / dx).astype(int)
    hs = {}
    for b, y in zip(bins, p[:, 1]):
        hs[b] = max(hs.get(b, -1e9), y)
    keys = sorted(hs)
    h = np.array([hs[k] for k in keys])
    return t, (min(keys) * dx, (max(keys) + 1) * dx), h


def report_gravity(runs, scale):
    rows, d = [], {}
    for key in ("viscous", "bingham"):
        r = runs.get("gravity-" + key)
        if r is None:
            continue
        t, v = r.probe("X60-Y10", "velocity")
        _, u = r.probe("X60-Y10", "displacement")
        sp = speed(v)
        i = int(np.argmax(sp))
        ts, ext, h = surface_heights(r)
        inner = h[2:-2] if len(h) > 6 else h
        d[key] = dict(peak=sp[i], tpeak=t[i], disp=float(speed(u)[-1]), dispx=float(u[-1][0]),
                      vend=sp[-1], ts=ts, ext=ext, hmax=h.max(), hmin=inner.min(), hmean=inner.mean(),
                      r=r)
    s = ["### Gravity flow (§3.5.3, Tables 3.5–3.6)", "",
         "Probe X60-Y10 (the particle starting at x = 60 cm, y = 10 cm); surface = height of the "
         "highest fluid particle in 2 cm bins of the last snapshot (the two end bins left out of "
         "the minimum). " + shortened("gravity", runs, scale) + ".", ""]
    th = {"viscous": ("—", "—", "level, 4.0 cm deep (0.2 × 0.2 m spread over 1 m)"),
          "bingham": ("about 0.5 × viscous, in the first 0.3 s", "about 0.5 × viscous",
                      "frozen with a slope")}
    for key, x in d.items():
        r = x["r"]
        shape = "x = %.2f–%.2f m, height %.1f–%.1f cm (mean %.1f), max − min %.1f cm" % (
            x["ext"][0], x["ext"][1], 100 * x["hmin"], 100 * x["hmax"], 100 * x["hmean"],
            100 * (x["hmax"] - x["hmin"]))
        rows.append([key, "%.3f m/s at t = %.3f s" % (x["peak"], x["tpeak"]), th[key][0],
                     "%.3f m (x: %.3f)" % (x["disp"], x["dispx"]), th[key][1],
                     "%.4f m/s" % x["vend"], shape + " at t = %.2f s" % x["ts"], th[key][2],
                     r.status(), "%d" % r.steps, "%.0f" % r.wall])
    s.append(table(["fluid", "peak speed (ours)", "thesis", "displacement at end (ours)", "thesis",
                    "speed at end", "surface at end (ours)", "thesis", "outcome", "steps", "wall (s)"], rows))
    if "viscous" in d and "bingham" in d:
        ratio = d["bingham"]["peak"] / d["viscous"]["peak"]
        dr = d["bingham"]["disp"] / d["viscous"]["disp"]
        s += ["", "Bingham / viscous peak speed: **%.2f** (thesis: about 0.5, error %s); "
              "displacement ratio at t = %.2f s: %.2f (thesis: about 0.5 at 5 s)."
              % (ratio, pct_err(ratio, 0.5), d["bingham"]["ts"], dr)]
    return "\n".join(s)


def report_poiseuille(runs, scale):
    rows = []
    for k in POIS_CAPS:
        r = runs.get("poiseuille-cap%d" % k)
        if r is None:
            continue
        rh = rheology(r.case)
        mu, ty = rh["plastic_viscosity"], rh["yield_stress"]
        rho = next(iter(r.case["materials"].values()))["density"]
        F = r.case["physics"]["gravity"][0]
        W = 1e-3
        L = W / 2
        s0 = ty / (rho * F)
        t, g = r.last_snap()
        m = r.fluid_mask(g)
        y = g["position"][()][m][:, 1]
        u = g["velocity"][()][m][:, 0]
        sabs = np.abs(y - L)
        se = np.maximum(sabs, s0)
        ua = rho * F / (2 * mu) * (L ** 2 - se ** 2) - ty / mu * (L - se)
        umax = rho * F / (2 * mu) * (L ** 2 - s0 ** 2) - ty / mu * (L - s0)
        linf = np.max(np.abs(u - ua)) / umax
        plug = sabs < s0
        eplug = np.max(np.abs(u[plug] - umax)) / umax if plug.any() else float("nan")
        l2 = math.sqrt(np.mean((u - ua) ** 2) / np.mean(ua ** 2))
        dt = r.t_end / r.steps if r.steps > 0 else float("nan")
        muq = g["effective_viscosity"][()][m] if "effective_viscosity" in g else None
        # Aitken extrapolation of the centre-line speed to t -> infinity (samples 0.1 s apart)
        tc, vc = r.probe("centre", "velocity")
        vc = np.asarray(vc)[:, 0]
        u3 = [float(np.interp(tc[-1] - d, tc, vc)) for d in (0.2, 0.1, 0.0)]
        d1, d2 = u3[1] - u3[0], u3[2] - u3[1]
        rr = d2 / d1 if d1 != 0 else 0.0
        uinf = u3[2] + d2 * rr / (1 - rr) if 0 < rr < 1 else float("nan")
        rows.append(["%d μ_B = %g Pa s" % (k, k * mu), "%.2f" % t, "%.2f" % (100 * linf), "%.2f" % (100 * l2),
                     "%+.2f" % (100 * (np.mean(u[plug]) - umax) / umax), "%+.2f" % (100 * (uinf - umax) / umax),
                     "%.3g" % dt, "%d" % r.steps, "%.1f" % r.wall,
                     fmt(float(muq.max()) / mu if muq is not None else None), r.status()])
    s = ["### Bingham Poiseuille: the regularisation cap against wall time", "",
         "cases/bingham-poiseuille.json (not in the thesis; analytic plug flow) with the bilinear cap "
         "swept, adaptive dt (viscous factor 0.125). Errors of the final snapshot's fluid particles "
         "against u = ρF/(2μ_B)(L² − s²) − τ_y/μ_B (L − |s|) outside the plug |s| < τ_y/(ρF) = 0.15 mm "
         "and flat inside, relative to the analytic plug speed. " + shortened("poiseuille", runs, scale) +
         ". The plug is still speeding up at the end (a stiffer plug approaches its steady speed "
         "more slowly), so the centre-line speed is also extrapolated to t → ∞ from its last three "
         "samples 0.1 s apart (Aitken).", "",
         table(["cap", "t (s)", "L_inf (%)", "L2 (%)", "plug speed error (%)",
                "centre speed extrapolated to steady (%)", "mean dt (s)", "steps", "wall (s)",
                "max μ_eff / μ_B", "outcome"], rows)]
    return "\n".join(s)


def front_at(t, x, tq):
    if tq > t[-1] + 1e-9:
        return float("nan")
    return float(np.interp(tq, t, x))


def report_mudflow(runs, scale):
    H, a = 0.1, 2.0
    Ts = (2, 5, 10, 15)
    times = (1.0, 2.0, 5.0, 8.0)
    rows, rows2 = [], []
    for name, r in runs.items():
        try:
            t, x = r.probe("front", "front_x")
        except KeyError:
            continue
        x = np.asarray(x).reshape(-1)
        fin = x[-1]
        # arrest: earliest time after which the front moves less than one spacing (0.01 m)
        moving = np.where(fin - x >= 0.01)[0]
        ta = t[moving[-1] + 1] if len(moving) and moving[-1] + 1 < len(t) else float("nan")
        arrested = len(moving) and t[-1] - ta > 0.5
        j = np.searchsorted(t, t[-1] - 0.5)
        vf = (x[-1] - x[j]) / max(t[-1] - t[j], 1e-9)
        cells = [name.replace("mudflow-", "")]
        for T in Ts:
            cells.append(fmt(front_at(t, x, T / math.sqrt(G / H)) / H))
        for tq in times:
            cells.append(fmt((front_at(t, x, tq) - a) / H))
        cells += [("%.2f s" % ta) if arrested else "not by %.2f s" % t[-1], "%.3f" % vf,
                  "%.2f" % ((fin - a) / H), r.status(), "%d" % r.steps, "%.0f" % r.wall]
        rows.append(cells)
    s = ["### Mudflow dam break (§4.2)", "",
         "Leading edge = the surge_front probe (x of the farthest fluid particle). X = x/H from the back "
         "wall at T = t √(g/H); run-out = (x − a)/H beyond the gate (a = 2 m, H = 0.1 m). Arrest = the "
         "earliest time after which the front moves less than one spacing (1 cm) until the end of the run "
         "(needs 0.5 s of stillness to count). " + shortened("mudflow", runs, scale) + ".", "",
         "Thesis: run-out about 5 H at t = 1 s, about 9 H, frozen, by t = 8 s.", ""]
    head = ["variant"] + ["X at T=%d" % T for T in Ts] + ["(x−a)/H at t=%gs" % tq for tq in times] + \
        ["arrest", "front speed last 0.5 s (m/s)", "run-out at end (H)", "outcome", "steps", "wall (s)"]
    s.append(table(head, rows))
    s += ["", "Thesis row: (x−a)/H ≈ 5 at t = 1 s, ≈ 9 at t = 8 s (frozen)."]
    return "\n".join(s)


DEPTHS = (("3cm", 0.03), ("12cm", 0.12), ("21cm", 0.21), ("28cm", 0.28))
MU_TABLE41 = 3.4 * 98.0665  # 3.4 gf s / cm^2 in Pa s


def lateral_figures(r, horizon=None):
    d = {}
    t, v = r.probe("centre-3cm", "velocity")
    keep = t <= (horizon + 1e-9) if horizon else np.ones(len(t), bool)
    vx = np.asarray(v)[:, 0][keep]
    sp = speed(v)[keep]
    i = int(np.argmax(sp))
    d["peak"], d["tpeak"] = sp[i], t[keep][i]
    _, gd = r.probe("centre-3cm", "shear_rate")
    _, me = r.probe("centre-3cm", "effective_viscosity")
    d["gd_peak"], d["mu_peak"] = np.asarray(gd)[keep][i], np.asarray(me)[keep][i]
    n = np.count_nonzero(keep) - 1
    d["t_end"] = t[keep][-1]
    for lab, _ in DEPTHS:
        tt, vv = r.probe("centre-" + lab, "velocity")
        _, uu = r.probe("centre-" + lab, "displacement")
        d["v_" + lab] = float(np.asarray(vv)[keep][-1][0])
        d["u_" + lab] = float(np.asarray(uu)[keep][-1][0])
        _, si = r.probe("centre-" + lab, "strain_invariant")
        d["g_" + lab] = float(np.asarray(si)[keep][-1])
    gds, mus = [], []
    for lab, _ in DEPTHS:
        tt, g1 = r.probe("centre-" + lab, "shear_rate")
        _, m1 = r.probe("centre-" + lab, "effective_viscosity")
        k2 = keep & (tt > 0.05)
        gds.append(np.asarray(g1)[k2])
        mus.append(np.asarray(m1)[k2])
    gds, mus = np.concatenate(gds), np.concatenate(mus)
    d["gd_range"] = (gds.min(), gds.max()) if len(gds) else (float("nan"),) * 2
    d["mu_range"] = (mus.min(), mus.max()) if len(mus) else (float("nan"),) * 2
    cap = rheology(r.case)["regularisation"]["max_viscosity"]
    d["capped"] = float(np.mean(mus >= 0.999 * cap)) if len(mus) else float("nan")
    for xs in ("0.5", "1.5", "2.5"):
        tt, ux = r.probe("section-x%sm" % xs, "displacement_x")
        _, uy = r.probe("section-x%sm" % xs, "displacement_y")
        mag = np.sqrt(np.asarray(ux) ** 2 + np.asarray(uy) ** 2)[keep]
        d["umax_top_" + xs] = float(mag[:, -1].max())
        d["umax_mid_" + xs] = float(mag[:, mag.shape[1] // 2].max())
    return d


def report_lateral(runs, scale):
    s = ["### Lateral spreading, EFM-3 (§4.3, Tables 4.1–4.4)", "",
         "Central section x = 1.5 m, particle probes starting at depths 3, 12, 21, 28 cm; x-sections "
         "at 0.5, 1.5, 2.5 m (line probes, 15 samples; top = the sample 1 cm under the initial "
         "surface, mid = 15 cm). Table 4.1 EFM-3: peak surface velocity 7.0 cm/s, γ̇ 0.28 1/s, μ 3.4 "
         "gf·s/cm² = %.0f Pa s, γ_c 0.23. The runs are the shipped files cases/lateral-spreading/*.json: "
         "dt = 1e-4 s with the bilinear cap 1000 Pa s and recovered η_y bounded at 300 Pa s; dt = 1e-5 s "
         "with 1e4 and 3000 Pa s. %s." % (MU_TABLE41, shortened("lateral", {k: v for k, v in runs.items()
                                                                   if "1e-4" in k}, scale)) +
         " The dt = 1e-5 s runs: %s; they are compared with the dt = 1e-4 s run over the same horizon."
         % shortened("lateral_fine", {k: v for k, v in runs.items() if "1e-5" in k}, scale), ""]
    rows, rows2, rows3, rows4 = [], [], [], []
    thesis_g21 = {"case1": "> 40 % (12 s)", "case3": "< 20 % (12 s)"}
    for key in LAT_CASES:
        for dtk in ("dt1e-4", "dt1e-5"):
            r = runs.get("lat-%s-%s" % (key, dtk))
            if r is None:
                continue
            try:
                d = lateral_figures(r)
            except Exception as e:
                rows.append([key, dtk, "extraction failed: %s" % e] + [""] * 8)
                continue
            lab = "%s, %s" % (key, dtk.replace("dt", "dt = "))
            rows.append([lab, "%.2f" % (100 * d["peak"]), "7.0", pct_err(100 * d["peak"], 7.0),
                         ("%.2f" % d["tpeak"]) + (" (end of run: still rising)" if d["tpeak"] >= d["t_end"] - 0.015 else ""),
                         "%.3g" % d["gd_peak"], "0.28", "%.3g" % d["mu_peak"],
                         "%.0f" % MU_TABLE41, r.status(), "%d" % r.steps, "%.0f" % r.wall])
            rows2.append([lab, "%.2f" % d["t_end"]] +
                         ["%.2f / %.2f" % (100 * d["v_" + l], 100 * d["u_" + l]) for l, _ in DEPTHS] +
                         ["%.1f" % (100 * d["g_21cm"]), thesis_g21.get(key, "—"), "%.1f" % (100 * d["g_3cm"]),
                          "0.23 (γ_c)"])
            rows3.append([lab] + ["%.2f / %.2f" % (100 * d["umax_top_" + xs], 100 * d["umax_mid_" + xs])
                                  for xs in ("0.5", "1.5", "2.5")])
            rows4.append([lab, "%.3g – %.3g" % d["gd_range"], "%.3g – %.3g" % d["mu_range"],
                          "%.0f %%" % (100 * d["capped"])])
    s.append(table(["run", "peak surface speed (cm/s)", "thesis (Table 4.1)", "error", "t of peak (s)",
                    "γ̇ at peak (1/s)", "Table 4.1", "μ_eff at peak (Pa s)", "Table 4.1", "outcome",
                    "steps", "wall (s)"], rows))
    s += ["", "At the end of each run, central section: velocity / displacement along the slope (cm/s / cm) at "
          "each depth, and the strain invariant γ (eq. 4.3) at 21 cm and at 3 cm:", "",
          table(["run", "t (s)"] + ["%s: v / u" % l for l, _ in DEPTHS] +
                ["γ at 21 cm (%)", "thesis", "γ at 3 cm (%)", "Table 4.1"], rows2),
          "", "Maximum displacement over the run at x = 0.5, 1.5, 2.5 m (cm, top / mid sample):", "",
          table(["run", "x = 0.5 m", "x = 1.5 m", "x = 2.5 m"], rows3),
          "", "γ̇ against μ_eff on the four central probes (t > 0.05 s), and the share of samples at the cap:", "",
          table(["run", "γ̇ (1/s)", "μ_eff (Pa s)", "samples at cap"], rows4)]
    # same-horizon comparison dt = 1e-5 vs 1e-4
    cmp_rows = []
    for key in LAT_CASES:
        rf, rc = runs.get("lat-%s-dt1e-5" % key), runs.get("lat-%s-dt1e-4" % key)
        if rf is None or rc is None:
            continue
        try:
            df = lateral_figures(rf)
            dc = lateral_figures(rc, horizon=df["t_end"])
        except Exception:
            continue
        hz = "%.2f" % df["t_end"]
        if rc.t_end < df["t_end"] - 1e-6:
            hz += " (the 1e-4 run stopped at %.3g s)" % rc.t_end
        cmp_rows.append([key, hz, "%.3f / %.3f" % (100 * dc["peak"], 100 * df["peak"]),
                         "%.3f / %.3f" % (100 * dc["u_3cm"], 100 * df["u_3cm"]),
                         "%.3f / %.3f" % (100 * dc["u_21cm"], 100 * df["u_21cm"]),
                         "%.2f / %.2f" % (100 * dc["g_21cm"], 100 * df["g_21cm"]),
                         "%.0f / %.0f" % (rc.wall * df["t_end"] / max(rc.t_end, 1e-9), rf.wall)])
    if cmp_rows:
        s += ["", "dt = 1e-4 s (caps 1000 / 300) against dt = 1e-5 s (caps 1e4 / 3000) over the same horizon:", "",
              table(["case", "horizon (s)", "peak speed 3 cm (cm/s)", "u at 3 cm (cm)", "u at 21 cm (cm)",
                     "γ at 21 cm (%)", "wall (s; 1e-4 prorated)"], cmp_rows)]
    return "\n".join(s)


def report_thickness(runs, scale):
    rows, fit = [], {}
    for S in THICK_S:
        for H in THICK_H:
            r = runs.get("thick-H%d-S%d" % (round(H * 100), S))
            if r is None:
                continue
            h = r.case["bodies"][0]["box"]["max"][1]
            t, v = r.probe("surface", "velocity")
            sp = speed(v)
            i = int(np.argmax(sp))
            peaked = t[i] < t[-1] - 0.1 and sp[-1] < 0.98 * sp[i]
            Hc = 100 * h
            V = 100 * sp[i]
            fit.setdefault(S, []).append((Hc, V, t[i], peaked))
            rows.append(["%d %%" % S, "%.0f (%d rows)" % (Hc, round(h / 0.02)), "%.2f" % V,
                         "%.2f" % (1.27 * math.sqrt(Hc)), pct_err(V, 1.27 * math.sqrt(Hc)),
                         ("%.2f" % t[i]) + ("" if peaked else " (still rising)"),
                         "%.1f" % ((1.8 if S == 3 else 2.3) * math.sqrt(Hc)),
                         "%.2f" % ((1.8 if S == 3 else 2.3) / math.sqrt(Hc)),
                         r.status(), "%d" % r.steps, "%.0f" % r.wall])
    s = ["### Velocity against layer thickness and slope (§4.4)", "",
         "Built from lateral-spreading-case1.json: box height H (rows = round(H/0.02)), slope 3 % or 5 %, "
         "η = 1 Pa s, τ_min from eq. 4.1 at mid-depth with that slope, no recovery; the surface probe is "
         "the particle starting 1 cm under the surface of the central section. " +
         shortened("thickness", runs, scale) + ". Thesis eq. 4.5: V = 1.27 √H (cm/s, cm); eqs. 4.6/4.7: "
         "T = 1.8 √H (3 %) and 2.3 √H (5 %) as printed, which grows with H although the text says thicker "
         "layers peak sooner; T = 1.8/√H and 2.3/√H is the other reading (both with H in cm).", "",
         table(["slope", "H (cm)", "peak V (cm/s)", "eq. 4.5", "error", "t of peak (s)",
                "T as printed", "T = c/√H", "outcome", "steps", "wall (s)"], rows)]
    lines = []
    for S, pts in fit.items():
        Hc = np.array([p[0] for p in pts])
        V = np.array([p[1] for p in pts])
        T = np.array([p[2] for p in pts])
        a = float(np.sum(V * np.sqrt(Hc)) / np.sum(Hc))
        ok = np.array([p[3] for p in pts])
        line = "slope %d %%: V = **%.3f** √H (thesis 1.27, %s)" % (S, a, pct_err(a, 1.27))
        if ok.any():
            b1 = float(np.sum(T[ok] * np.sqrt(Hc[ok])) / np.sum(Hc[ok]))
            b2 = float(np.sum(T[ok] / np.sqrt(Hc[ok])) / np.sum(1 / Hc[ok]))
            sl = np.polyfit(np.log(Hc[ok]), np.log(T[ok]), 1)[0] if ok.sum() >= 2 else float("nan")
            line += "; time to peak fitted as T = %.2f √H or T = %.2f / √H (thesis %.1f); log-log slope of T(H) %.2f" % (
                b1, b2, 1.8 if S == 3 else 2.3, sl)
        if not ok.all():
            line += "; %d of %d runs had not peaked by the end" % ((~ok).sum(), len(ok))
        lines.append("- " + line + ".")
    s += [""] + lines
    return "\n".join(s)


def report_pile(runs, scale):
    rows, rows2 = [], []
    thesis = {"norecovery": {"A@0.5": "0.012", "E@end": "0.085 (12 s)", "strain": "47 %"},
              "recovery": {"A@0.5": "—", "E@end": "max 1 cm/s at 3 s, halved by 12 s", "strain": "25 %"}}
    for key in ("norecovery", "recovery", "norecovery-c10", "recovery-c10-adaptive"):
        r = runs.get("pile-" + key)
        if r is None:
            continue
        te = r.t_end
        cells = [key]
        mx = {}
        for tq in (0.5, te):
            for p in "ABCDEF":
                t, vx = r.probe("path-" + p, "velocity_x")
                _, vy = r.probe("path-" + p, "velocity_y")
                _, sup = r.probe("path-" + p, "support")
                j = int(np.argmin(np.abs(t - tq)))
                spd = np.sqrt(vx[j] ** 2 + vy[j] ** 2)
                spd = np.where(sup[j] > 0.5, spd, 0.0)
                mx[(p, tq)] = (float(spd.max()), float(t[j]))
        for tq in (0.5, te):
            cells.append(" / ".join("%.4f" % mx[(p, tq)][0] for p in "ABCDEF"))
        th = thesis[key.split("-")[0]]
        rows.append([key, "t = %.2f" % mx[("A", 0.5)][1], cells[1], th["A@0.5"],
                     "t = %.2f" % mx[("A", te)][1], cells[2], th["E@end"], r.status(),
                     "%d" % r.steps, "%.0f" % r.wall])
        for k in r.snaps():
            tt, g = r.snap(k)
            m = r.fluid_mask(g)
            y = g["yielded"][()][m] if "yielded" in g else None
            si = g["strain_invariant"][()][m] if "strain_invariant" in g else None
            v = speed(g["velocity"][()][m])
            rows2.append([key, "%.2f" % tt, fmt(float(np.mean(y > 0.5)) if y is not None else None),
                          "%.1f" % (100 * float(si.max())) if si is not None else "—",
                          "%.1f" % (100 * float(np.median(si))) if si is not None else "—",
                          "%.4f" % float(v.max()), th["strain"] if abs(tt - te) < 1e-6 else ""])
    s = ["### Flow around a pile (§4.5, Table 4.5)", "",
         "Max speed (m/s) along paths A–F (line probes; samples with kernel support < 0.5, i.e. inside "
         "the pile, left out) at t = 0.5 s and at the end. " + shortened("pile", runs, scale) + ".", "",
         table(["run", "", "A / B / C / D / E / F at 0.5 s", "thesis A", "", "A / B / C / D / E / F at end",
                "thesis E", "outcome", "steps", "wall (s)"], rows), "",
         "(norecovery / recovery: the shipped files; -c10: sound speed 10 m/s; -adaptive: adaptive dt.)", "",
         "Snapshots: fraction of yielded particles, strain invariant γ (max, median), max speed:", "",
         table(["run", "t (s)", "yielded fraction", "max γ (%)", "median γ (%)", "max speed (m/s)",
                "thesis max γ at 12 s"], rows2)]
    return "\n".join(s)


