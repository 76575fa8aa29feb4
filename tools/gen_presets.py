#!/usr/bin/env python3
"""Generate pulsescope's built-in presets from the shared data tables.

Run from the repository root:

    python3 tools/gen_presets.py [DATA] [--out DIR]      # DATA defaults to tools/data
    python3 tools/gen_presets.py --variants DIR          # modelling variants of the two
                                                         # network55 readings (see below)
    python3 tools/gen_presets.py --tube-law-scan DIR     # the 19 readings of the tube-law
                                                         # scan (tools/tube_law_scan.sh)

DATA is a copy of the project's shared data tables (tools/data/, each folder with its README
naming the sources); `tests/presets_generated.rs` regenerates the presets from it into a
temporary directory and checks that they equal the committed files byte for byte.

Reads (never at run time of pulsescope, only here):
  <data>/network55/arteries.csv                          -> presets/network55.toml,
                                                            presets/network55-paper-beta.toml
  <data>/benchmarks/boileau2015_*/                       -> presets/benchmarks/*/ (TOML + CSV copies)
  <data>/benchmarks/boileau2015_adan56/                  -> presets/benchmarks/adan56/
and writes presets/stent.toml (a documented stand-in, no source data).

Prints the derived nominal numbers (resistance scale, total resistance, mean pressure,
compliances) that the TOML comments also carry.
"""
import csv
import math
import os
import shutil
import sys

DATA = "tools/data"
OUT = "presets"
PA_PER_MMHG = 133.322387415
ML = 1e-6


def f(x):
    """A float as TOML text (shortest round-trip repr)."""
    x = float(x)
    r = repr(x)
    if "inf" in r or "nan" in r:
        raise ValueError(x)
    return r


def farr(xs):
    return "[" + ", ".join(f(x) for x in xs) + "]"


def q(s):
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


# ---------------------------------------------------------------------------------------------
# Shared physics (the same formulas the loader applies; see src/preset.rs)
# ---------------------------------------------------------------------------------------------

def c0(beta, a0, rho):
    return math.sqrt(beta * math.sqrt(a0) / (2.0 * rho))


def z0(beta, a0, rho):
    return rho * c0(beta, a0, rho) / a0


def friction_resistance(mu, zeta, length, a0):
    return 2.0 * (zeta + 2.0) * math.pi * mu * length / a0 ** 2


def tree_resistance(root, children, r_seg, r_term):
    """Series/parallel reduction of a tree: r_seg[v] in series with the parallel sum of the
    daughters, or with the terminal resistance r_term[v]."""
    def tot(v):
        d = children.get(v, [])
        if not d:
            return r_seg[v] + r_term[v]
        return r_seg[v] + 1.0 / sum(1.0 / tot(k) for k in d)
    return tot(root)


# ---------------------------------------------------------------------------------------------
# network55
# ---------------------------------------------------------------------------------------------

GROUPS55 = [
    ("aorta", [1, 2, 14, 18, 27, 28, 35, 37, 39, 41]),
    ("head & shoulders", [3, 4, 5, 6, 12, 13, 15, 16, 17, 19, 20]),
    ("right upper limb", [7, 8, 9, 10, 11]),
    ("left upper limb", [21, 22, 23, 24, 25]),
    ("organs", [26, 29, 30, 31, 32, 33, 34, 36, 38, 40]),
    ("left lower limb", [42, 44, 45, 46, 47, 48, 49]),
    ("right lower limb", [43, 50, 51, 52, 53, 54, 55]),
]

# Names corrected from the table's `name_note` column (printed L/R labels contradict topology).
NAME_FIX55 = {
    20: "L. Vertebral",
    42: "L. Common Iliac",
    43: "R. Common Iliac",
    44: "L. External Iliac",
    54: "R. Posterior Tibial",
}

RHO55 = 1021.0
MU55 = 4.0e-3
ZETA55 = 9.0
T55, QMEAN55, QMAX55, N55 = 0.86, 100.0, 650.0, 13
# Nominal set-up shared by both 55-artery presets.
TARGET_MMHG = 95.0
P_VENOUS_MMHG = 0.0
# Poisson ratio of the paper's tube law beta = sqrt(pi) h0 E / ((1 - nu^2) A0).
NU_PAPER = 0.5

# The two built-in 55-artery networks. `beta`: "table" takes the Sherwin table's beta as printed;
# "paper" builds it from the reference wall data (h_m_ref, E_Pa_ref) with the paper's formula.
NETWORK55_VARIANTS = {
    # Peripheral compliance 0.5 ml/mmHg: the reading the README's rule picked (issue 19's
    # tube-law reading scan; was 0.25 before it). See the comment block written into the preset.
    "network55": dict(beta="table", c_periph=0.5, r1="a0", p_venous=P_VENOUS_MMHG, n=N55,
                      target=TARGET_MMHG),
    # Peripheral compliance of the physiological network: the 1D part holds 0.98 ml/mmHg at the
    # operating pressure, so 0.5 ml/mmHg brings the total to about 1.5 ml/mmHg, the middle of the
    # adult range (see the comment block written into the preset).
    "network55-paper-beta": dict(beta="paper", c_periph=0.5, r1="a0", p_venous=P_VENOUS_MMHG,
                                 n=N55, target=TARGET_MMHG),
}
PERIPHERAL_C_ML_PER_MMHG = NETWORK55_VARIANTS["network55"]["c_periph"]


def paper_beta(h, e, a0):
    return math.sqrt(math.pi) * h * e / ((1.0 - NU_PAPER ** 2) * a0)


def compliance_1d(ids, a0, beta, length, rho, p):
    """Volume compliance sum L dA/dp of the segments `ids` at transmural pressure p (Pa):
    with sqrt(A(p)) = sqrt(A0) + p/beta, dA/dp = 2 sqrt(A(p))/beta. At p = 0 this is
    sum A0 L/(rho c0^2)."""
    return sum(length[i] * 2.0 * (math.sqrt(a0[i]) + p / beta[i]) / beta[i] for i in ids)


def network55_model(v):
    """Derived numbers of one 55-artery variant `v` (a NETWORK55_VARIANTS entry)."""
    rows = read_csv(os.path.join(DATA, "network55", "arteries.csv"))
    art = {int(r["id"]): r for r in rows}
    assert sorted(art) == list(range(1, 56))
    children = {i: [int(k) for k in r["daughter_ids"].split(";") if k] for i, r in art.items()}
    a0 = {i: float(r["A0_m2"]) for i, r in art.items()}
    length = {i: float(r["length_m"]) for i, r in art.items()}
    h = {i: float(r["h_m_ref"]) for i, r in art.items()}
    e = {i: float(r["E_Pa_ref"]) for i, r in art.items()}
    if v["beta"] == "table":
        k = v.get("beta_factor", 1.0)
        beta = {i: k * float(r["beta_Pa_per_m"]) for i, r in art.items()}
    else:
        beta = {i: paper_beta(h[i], e[i], a0[i]) for i in art}
    ratio = [beta[i] / float(art[i]["beta_Pa_per_m"]) for i in art]
    terminals = [i for i in art if not children[i]]
    assert len(terminals) == 28
    rt = {i: float(art[i]["Rt"]) for i in terminals}
    zt = {i: z0(beta[i], a0[i], RHO55) for i in terminals}
    r_t = {i: zt[i] * (1 + rt[i]) / (1 - rt[i]) for i in terminals}
    r_seg = {i: friction_resistance(MU55, ZETA55, length[i], a0[i]) for i in art}
    pv = v["p_venous"] * PA_PER_MMHG

    def total(s):
        return tree_resistance(1, children, r_seg, {i: s * r_t[i] for i in terminals})

    qmean = QMEAN55 * ML
    target = v["target"] * PA_PER_MMHG
    lo, hi = 1e-3, 10.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if total(mid) * qmean + pv > target:
            hi = mid
        else:
            lo = mid
    s_exact = 0.5 * (lo + hi)
    s = float("%.6g" % s_exact)
    r_total = total(s)
    to_ml = 1.0 / ML * PA_PER_MMHG
    p_op = r_total * qmean + pv
    # Transmural operating pressure: the tube law reaches A0 at p_ext (0 for the built-ins).
    p_tm = p_op - v.get("p_ext_mmhg", 0.0) * PA_PER_MMHG
    ids = list(art)
    aorta = GROUPS55[0][1]
    m = dict(
        art=art, children=children, a0=a0, length=length, beta=beta, h=h, e=e, terminals=terminals,
        rt=rt, zt=zt, r_t=r_t, r_seg=r_seg, s_exact=s_exact, s=s, r_total=r_total, p_op=p_op,
        p_ext=v.get("p_ext_mmhg", 0.0) * PA_PER_MMHG, beta_ratio=(min(ratio), max(ratio)),
    )
    m["nums"] = dict(
        raw_parallel=1.0 / sum(1.0 / r_t[i] for i in terminals) / PA_PER_MMHG * ML,
        total_s1=total(1.0) / PA_PER_MMHG * ML,
        p_s1=total(1.0) * qmean / PA_PER_MMHG,
        s_exact=s_exact,
        s=s,
        r_total=r_total,
        r_total_mmhg=r_total / PA_PER_MMHG * ML,
        p_mean=p_op / PA_PER_MMHG,
        r_fric_aorta=sum(r_seg[i] for i in aorta) / PA_PER_MMHG * ML,
        c_net=compliance_1d(ids, a0, beta, length, RHO55, 0.0),
        c_net_ml=compliance_1d(ids, a0, beta, length, RHO55, 0.0) * to_ml,
        c_aorta_ml=compliance_1d(aorta, a0, beta, length, RHO55, 0.0) * to_ml,
        c_net_op_ml=compliance_1d(ids, a0, beta, length, RHO55, p_tm) * to_ml,
        c_aorta_op_ml=compliance_1d(aorta, a0, beta, length, RHO55, p_tm) * to_ml,
        c_total_ml=compliance_1d(ids, a0, beta, length, RHO55, 0.0) * to_ml + v["c_periph"],
        c_total_op_ml=compliance_1d(ids, a0, beta, length, RHO55, p_tm) * to_ml + v["c_periph"],
        min_r2_ratio=min((s * r_t[i] - zt[i]) / zt[i] for i in terminals),
        c0_root=c0(beta[1], a0[1], RHO55),
        beta_ratio_min=min(ratio),
        beta_ratio_max=max(ratio),
    )
    return m


def z_at(beta, a0, p_tm, rho):
    """Characteristic impedance rho c(A)/A [Pa s/m^3] at transmural pressure p_tm [Pa]:
    sqrt(A) = sqrt(A0) + p_tm/beta, c(A) = sqrt(beta sqrt(A)/(2 rho))."""
    a = (math.sqrt(a0) + p_tm / beta) ** 2
    return rho * math.sqrt(beta * math.sqrt(a) / (2.0 * rho)) / a


def tree_mean_flow(m, r_term, pv, q):
    """Steady flow through the tree with terminal resistances `r_term` draining to `pv`:
    (inlet pressure of every segment, mean flow of every segment)."""
    children, r_seg = m["children"], m["r_seg"]
    tot = {}

    def total(v):
        d = children[v]
        tot[v] = r_seg[v] + (r_term[v] if not d else 1.0 / sum(1.0 / total(k) for k in d))
        return tot[v]

    total(1)
    p_in, flow = {1: pv + tot[1] * q}, {1: q}
    stack = [1]
    while stack:
        v = stack.pop()
        p_end = p_in[v] - r_seg[v] * flow[v]
        for k in children[v]:
            p_in[k], flow[k] = p_end, (p_end - pv) / tot[k]
            stack.append(k)
    return p_in, flow


def terminal_operating_z(m, r_term, pv):
    """Z_op of every terminal: rho c/A at its outlet (uniform segments) with the tube law at the
    steady mean pressure of its midpoint, the pressure `pulsescope run` takes there."""
    p_in, flow = tree_mean_flow(m, r_term, pv, QMEAN55 * ML)
    return {i: z_at(m["beta"][i], m["a0"][i],
                    p_in[i] - 0.5 * m["r_seg"][i] * flow[i] - m["p_ext"], RHO55)
            for i in m["terminals"]}


def effective_rt(m, r_term, pv):
    """Mean over the terminals of the effective reflection coefficient
    (R1 + R2 - Z_op)/(R1 + R2 + Z_op) (see `terminal_operating_z`)."""
    z = terminal_operating_z(m, r_term, pv)
    return sum((r_term[i] - z[i]) / (r_term[i] + z[i]) for i in m["terminals"]) / len(z)


def rt_held_outlets(m, v):
    """Terminal resistances that hold every terminal's effective reflection coefficient at the
    table's rt: R1 + R2 = Z_op (1 + rt)/(1 - rt), with Z_op at the operating pressure
    (`terminal_operating_z`), and the venous pressure that keeps the nominal mean pressure
    R_total Qmean + p_v at the target. Z_op depends on the pressures, so this is a fixed point
    (converged to 1e-12 relative). Returns (R_T per terminal, p_v [Pa])."""
    target, q = v["target"] * PA_PER_MMHG, QMEAN55 * ML
    pv, z = 0.0, {i: m["zt"][i] for i in m["terminals"]}
    for _ in range(100):
        r_term = {i: z[i] * (1 + m["rt"][i]) / (1 - m["rt"][i]) for i in m["terminals"]}
        pv_new = target - tree_resistance(1, m["children"], m["r_seg"], r_term) * q
        z = terminal_operating_z(m, r_term, pv_new)
        if abs(pv_new - pv) <= 1e-12 * target:
            return r_term, pv_new
        pv = pv_new
    raise RuntimeError("rt-held outlets: no fixed point after 100 iterations")


def explicit_outlet(m, v, i):
    """R1, C, R2 of terminal i written out (variant outlets: R1 matched at A0 or at the
    operating pressure, where the segment's area is A(p) = (sqrt(A0) + p/beta)^2; or, for
    `rt_held`, R1 = Z0 and R1 + R2 from `rt_held_outlets`)."""
    a0, beta = m["a0"][i], m["beta"][i]
    if v["r1"] == "a0":
        r1 = m["zt"][i]
    else:
        r1 = z_at(beta, a0, m["p_op"] - m["p_ext"], RHO55)
    r_t = m["rt_held"][0] if v.get("rt_held") else {k: m["s"] * m["r_t"][k] for k in m["terminals"]}
    inv = {k: 1.0 / r_t[k] for k in m["terminals"]}
    c_k = v["c_periph"] * ML / PA_PER_MMHG * inv[i] / sum(inv.values())
    return r1, c_k, r_t[i] - r1


def gen_network55(name="network55", out_dir=None, v=None, explicit=False):
    out_dir = out_dir or OUT
    v = v or NETWORK55_VARIANTS[name]
    m = network55_model(v)
    if v.get("rt_held"):
        m["rt_held"] = rt_held_outlets(m, v)
    nums = m["nums"]
    art, children, a0, beta, length = m["art"], m["children"], m["a0"], m["beta"], m["length"]
    s, s_exact, r_total, p_mean = m["s"], nums["s_exact"], m["r_total"], nums["p_mean"]
    c0_root, c_periph = nums["c0_root"], v["c_periph"]
    group_of = {}
    for g, ids in GROUPS55:
        for i in ids:
            assert i not in group_of
            group_of[i] = g
    assert sorted(group_of) == list(range(1, 56))
    paper = v["beta"] == "paper"
    L = []
    w = L.append
    w("# pulsescope preset: the 55-artery human arterial network (Sherwin et al. 2003), as used by")
    w("# Brault, Dumas & Lucor (2017), doi:10.1002/cnm.2859.")
    if paper:
        w("# This is the PHYSIOLOGICAL reading: beta from the paper's own tube-law formula.")
    w("#")
    w("# GENERATED by tools/gen_presets.py from network55/arteries.csv of the project's shared data")
    w("# (itself read from the Sherwin table image in the Nektar++ user guide, cross-checked with the")
    w("# Nektar++ 55-artery XML inputs and the Ghigo/Wang 55-artery scripts; see presets/README.md).")
    w("# Do not edit by hand: change the generator and re-run it.")
    w("#")
    for line in v.get("note", []):
        w("# " + line if line else "#")
    w("# Units: SI unless the key names its unit (length_m, a0_m2, beta_pa_per_m, q_mean_ml_s, ...).")
    if paper:
        w("# Tube law: p = p_ext + beta (sqrt(A) - sqrt(A0)) with Brault et al.'s")
        w("#   beta = sqrt(pi) h0 E / ((1 - nu^2) A0),  nu = 1/2")
        w("# (the loader computes it from each artery's young_modulus_pa and wall_thickness_m). h0 and E")
        w("# are the reference wall data of the shared table (columns h_m_ref, E_Pa_ref: the")
        w("# Stergiopulos-type values of the Wang/Ghigo and pylsewave 55-artery inputs). The Sherwin")
        w("# table's own beta equals sqrt(pi) h0 E / (2 A0) with the same h0 and E, so this beta is")
        w("# %.3f-%.3f x the table's (8/3 up to the table's rounding). With rho = 1021 kg/m^3 it gives"
          % m["beta_ratio"])
        w("# c0 = %.3f m/s in the ascending aorta (the table's beta: 3.409 m/s)." % c0_root)
    else:
        w("# Tube law: p = p_ext + beta (sqrt(A) - sqrt(A0)); beta exactly as the table gives it (it cannot")
        w("# be rebuilt from h and E with the textbook formula, see the data README). With rho = 1021 kg/m^3")
        w("# it gives c0 = %.3f m/s in the ascending aorta." % c0_root)
    w("# Names: the corrected left/right labels of the table's name_note column are used:")
    w("#   20 = L. Vertebral, 42 = L. Common Iliac (feeds 44/45), 43 = R. Common Iliac (feeds 50/51),")
    w("#   54 = R. Posterior Tibial (daughter of 52 R. Femoral).")
    w("")
    w("name = %s" % q(name))
    if "description" in v:
        w("description = %s" % q(v["description"]))
    elif paper:
        w('description = "55 main systemic arteries (Sherwin et al. 2003), beta from the paper\'s '
          'formula sqrt(pi) h0 E/((1-nu^2) A0) (physiological stiffness), Stevens inflow, '
          'reflection-matched RCR outlets (Brault et al. 2017)"')
    else:
        w('description = "55 main systemic arteries (Sherwin et al. 2003) with Stevens inflow and '
          'reflection-matched RCR outlets (Brault et al. 2017)"')
    w("sources = [")
    w('  "Sherwin, Formaggia, Peiro & Franke (2003) IJNMF 43:673 / Sherwin, Franke, Peiro & Parker (2003) J Eng Math 47:217: segment table (length, A0, beta, Rt)",')
    w('  "Nektar++ 55-artery inputs (sasobadovinac/Nektar @ d489e921, solvers/PulseWaveSolver/Tests/Paper4_55Network.xml): rho = 1021 kg/m^3, topology",')
    w('  "Brault, Dumas & Lucor (2017) IJNMBE doi:10.1002/cnm.2859: groups, zeta = 9, Stevens inflow T = 0.86 s, Qmean = 100 ml/s, Qmax = 650 ml/s",')
    if paper:
        w('  "Wall thickness h0 and Young modulus E: Wang & Parker (2004) 55-artery inputs via A. Ghigo\'s scripts (jeanneventre/1Dbloodflow @ a3d3754f) = pylsewave data/Arterial_Network_55.txt (giorgosR/pylsewave @ 00582b91)",')
    w("]")
    w("groups = [" + ", ".join(q(g) for g, _ in GROUPS55) + "]")
    w("")
    w("[blood]")
    w("# rho: the Nektar++ 55-artery inputs (1.021e-3 kg/cm^3). mu: 4.0e-3 Pa s, the usual whole-blood")
    w("# value of 1D models (the Nektar inputs are inviscid and Brault et al. do not print theirs).")
    w("# zeta = 9: Brault et al. (friction f = -2 (zeta + 2) pi mu u, alpha = 1.1).")
    w("rho_kg_m3 = %s" % f(RHO55))
    w("mu_pa_s = %s" % f(MU55))
    w("zeta = %s" % f(ZETA55))
    w("")
    w("[inflow.stevens]")
    w("# Q(t) = K Qmean sin^n(pi s/T) cos(pi s/T - phi), mean-preserving K (SPEC section 2);")
    w("# phi is solved by the loader so that max Q = Qmax (about 0.25 rad here).")
    w("period_s = %s" % f(T55))
    w("q_mean_ml_s = %s" % f(QMEAN55))
    w("q_max_ml_s = %s" % f(QMAX55))
    w("n = %d" % v["n"])
    w("")
    if not explicit:
        write_outlet_rule(w, v, m)
    w("[solver]")
    w("# Paper defaults: order 3 with about 13 elements per metre (at least one per segment).")
    w("order = 3")
    w("elements_per_m = 13.0")
    w("cfl = 0.9")
    w('init = "windkessel"')
    w("# largest cycle-to-cycle pressure change at a monitored point, relative to its pulse pressure")
    w("periodic_tolerance = 1e-3")
    w("max_cycles = 20")
    w("samples_per_cycle = 100")
    w("")
    if paper:
        w("# One table per segment: id, name, group, length_m, a0_m2, the wall's young_modulus_pa and")
        w("# wall_thickness_m (beta in the comment), topology (parent / daughters) and, for the 28")
        w("# terminals, the table's reflection coefficient rt.")
    else:
        w("# One table per segment: id, name, group, length_m, a0_m2, beta_pa_per_m, topology")
        w("# (parent / daughters) and, for the 28 terminals, the table's reflection coefficient rt.")
    for i in range(1, 56):
        r = art[i]
        w("")
        w("[[artery]]")
        w("id = %d" % i)
        name_i = NAME_FIX55.get(i, r["name"])
        if i in NAME_FIX55 and NAME_FIX55[i] != r["name"]:
            w("# printed in the table as %s" % q(r["name"]))
        w("name = %s" % q(name_i))
        w("group = %s" % q(group_of[i]))
        w("length_m = %s" % f(length[i]))
        w("a0_m2 = %s" % f(a0[i]))
        if paper:
            w("# beta = %.6g Pa/m (table: %s), c0 = %.3f m/s"
              % (beta[i], f(float(r["beta_Pa_per_m"])), c0(beta[i], a0[i], RHO55)))
            w("young_modulus_pa = %s" % f(m["e"][i]))
            w("wall_thickness_m = %s" % f(m["h"][i]))
        else:
            w("beta_pa_per_m = %s" % f(beta[i]))
        if m["p_ext"]:
            w("p_ext_pa = %s" % f(m["p_ext"]))
        if r["parent_id"]:
            w("parent = %d" % int(r["parent_id"]))
        if children[i]:
            w("daughters = [%s]" % ", ".join(str(k) for k in children[i]))
        elif explicit:
            r1, ck, r2 = explicit_outlet(m, v, i)
            w("r1_pa_s_per_m3 = %s" % f(float("%.10g" % r1)))
            w("c_m3_per_pa = %s" % f(float("%.10g" % ck)))
            w("r2_pa_s_per_m3 = %s" % f(float("%.10g" % r2)))
            if v.get("rt_held"):
                pv = float("%.10g" % m["rt_held"][1])
            else:
                pv = v["p_venous"] * PA_PER_MMHG
            w("p_venous_pa = %s" % f(pv))
        else:
            w("rt = %s" % f(m["rt"][i]))
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, name + ".toml"), "w") as fh:
        fh.write("\n".join(L) + "\n")
    return nums


def write_outlet_rule(w, v, m):
    nums = m["nums"]
    s, s_exact, r_total, p_mean = m["s"], nums["s_exact"], m["r_total"], nums["p_mean"]
    c0_root, c_periph = nums["c0_root"], v["c_periph"]
    paper = v["beta"] == "paper"
    w("[outlets]")
    w("# Derivation of the RCR windkessel of every terminal that gives `rt` (applied by the loader):")
    w("#   c0  = sqrt(beta sqrt(A0) / (2 rho)),  Z0 = rho c0 / A0      (terminal segment, at its outlet)")
    w("#   R_T = Z0 (1 + rt) / (1 - rt)                                  (resistance implied by rt)")
    w("#   R1  = Z0,   R2 = resistance_scale * R_T - Z0   (must stay > 0, else the preset is rejected)")
    w("#   C_k = peripheral_compliance * (1/R_T,k) / sum_j (1/R_T,j)      (shared in proportion to flow)")
    w("#   p_venous = p_venous_mmhg")
    w("# Nominal numbers (printed by tools/gen_presets.py):")
    w("#   parallel sum of the raw R_T                        = %.4f mmHg s/ml" % nums["raw_parallel"])
    w("#   whole-network resistance at scale 1, with the")
    w("#   segments' Poiseuille R_f = 2 (zeta+2) pi mu L/A0^2 = %.4f mmHg s/ml -> %.1f mmHg at 100 ml/s"
      % (nums["total_s1"], nums["p_s1"]))
    w("#   resistance_scale for %.0f mmHg (bisection)          = %.9f, rounded to %s"
      % (v["target"], s_exact, repr(s)))
    w("#   total resistance R_total (series/parallel)         = %.6e Pa s/m^3 = %.5f mmHg s/ml"
      % (r_total, nums["r_total_mmhg"]))
    w("#   nominal mean pressure R_total * Qmean + p_venous   = %.3f mmHg" % p_mean)
    w("#   (the ten aortic segments' R_f sum to %.4f mmHg s/ml)" % nums["r_fric_aorta"])
    w("#   smallest R2/Z0 over the terminals                  = %.3f" % nums["min_r2_ratio"])
    w("# Compliance:")
    if paper:
        w("#   the 1D network's own volume compliance sum L dA/dp, dA/dp = 2 sqrt(A(p))/beta,")
        w("#   sqrt(A(p)) = sqrt(A0) + p/beta:")
        w("#     at A0 (p = 0)                          %.3f ml/mmHg (aorta %.3f)"
          % (nums["c_net_ml"], nums["c_aorta_ml"]))
        w("#     at the operating pressure p = %.0f mmHg  %.3f ml/mmHg (aorta %.3f)"
          % (p_mean, nums["c_net_op_ml"], nums["c_aorta_op_ml"]))
        w("#   Adult total arterial compliance is of the order of 1-2 ml/mmHg (about 1.5 ml/mmHg in")
        w("#   healthy middle-aged adults by the stroke-volume / pulse-pressure and area methods:")
        w("#   Chemla et al. 1998, Am J Physiol 274:H500; Stergiopulos, Segers & Westerhof 1999, Am J")
        w("#   Physiol 276:H424). The peripheral compliance %s ml/mmHg brings the total at the operating"
          % repr(c_periph))
        w("#   pressure to %.2f ml/mmHg (peripheral share %.0f %%; peripheral RC time R_total*C_periph"
          % (nums["c_total_op_ml"], 100 * c_periph / nums["c_total_op_ml"]))
        w("#   about %.2f s)." % (nums["r_total_mmhg"] * c_periph))
    elif "note" in v:
        w("#   the 1D network's own volume compliance sum L dA/dp, dA/dp = 2 sqrt(A(p))/beta at the")
        w("#   transmural pressure p: %.3f ml/mmHg at A0, %.3f ml/mmHg at the operating pressure"
          % (nums["c_net_ml"], nums["c_net_op_ml"]))
        w("#   (aorta %.3f), plus the scan's fixed peripheral compliance %s ml/mmHg = %.3f ml/mmHg."
          % (nums["c_aorta_op_ml"], repr(c_periph), nums["c_total_op_ml"]))
    else:
        w("#   the 1D network's own volume compliance sum(A0 L / (rho c0^2)) = %.4e m^3/Pa = %.3f ml/mmHg"
          % (nums["c_net"], nums["c_net_ml"]))
        w("#   (the aorta alone: %.3f ml/mmHg). It is large because the table's beta is soft" % nums["c_aorta_ml"])
        w("#   (c0 = %.2f m/s in the ascending aorta). Adult total arterial compliance is of the order" % c0_root)
        w("#   of 1-2 ml/mmHg, so the network alone is already at the upper end. The peripheral part,")
        w("#   %s ml/mmHg (%.0f %% of the total %.2f ml/mmHg at A0; peripheral RC time R_total*C_periph"
          % (repr(c_periph), 100 * c_periph / nums["c_total_ml"], nums["c_total_ml"]))
        w("#   about %.2f s), is the one the README's rule chose: of the tube-law reading scan (beta x"
          % (nums["r_total_mmhg"] * c_periph))
        w("#   {1 .. 2.66} x A0 at p_ext {0, 80, 95} mmHg, every reading with 0.5 ml/mmHg; the shipped")
        w("#   networks beside them), this reading reproduced the most of the paper's pre-registered")
        w("#   findings at full size (docs/paper_comparison.md). It was 0.25 ml/mmHg before.")
    w("# Venous pressure 0: R_T then carries the whole arterial-to-venous drop, as in the Nektar++")
    w("# inputs (pout = 0) and the Boileau et al. benchmarks (p_out = 0), and the initial windkessel")
    w("# pressure p_w = R_total Qmean + p_v (Brault et al. eq. A_init) equals the target mean pressure.")
    w("resistance_scale = %s" % repr(s))
    w("peripheral_compliance_ml_per_mmhg = %s" % f(c_periph))
    w("p_venous_mmhg = %s" % f(v["p_venous"]))
    w("")



# ---------------------------------------------------------------------------------------------
# Boileau 2015 single-vessel / bifurcation benchmarks
# ---------------------------------------------------------------------------------------------

def copy(src, dst):
    shutil.copyfile(src, dst)
    os.chmod(dst, 0o644)


def fourier_rows(path):
    rows = read_csv(path)
    keys = list(rows[0].keys())
    return [(int(r["n"]), float(r[keys[1]]), float(r[keys[2]])) for r in rows]


def write_fourier(w, rows, unit, period, extra=None):
    assert rows[0][0] == 0 and [r[0] for r in rows] == list(range(len(rows)))
    w("[inflow.fourier]")
    w("# Q(t) = a0 + sum_k a_k sin(2 pi k t / T + phi_k), coefficients exactly as in the source")
    if extra:
        for line in extra:
            w(line)
    w("period_s = %s" % f(period))
    w("mean_%s = %s" % (unit, f(rows[0][1])))
    w("amplitude_%s = %s" % (unit, farr(r[1] for r in rows[1:])))
    w("phase_rad = %s" % farr(r[2] for r in rows[1:]))


def gen_bifurcation():
    src = os.path.join(DATA, "benchmarks", "boileau2015_aortic_bifurcation")
    dst = os.path.join(OUT, "benchmarks", "aortic_bifurcation")
    os.makedirs(dst, exist_ok=True)
    par = {r["vessel"]: r for r in read_csv(os.path.join(src, "parameters.csv"))}
    rows = fourier_rows(os.path.join(src, "inflow_fourier_coefficients.csv"))
    L = []
    w = L.append
    w("# pulsescope preset: Boileau et al. (2015) benchmark 4, aortic bifurcation (abdominal aorta +")
    w("# two iliacs, RCR outlets); set-up of Xiao, Alastruey & Figueroa (2014).")
    w("# GENERATED by tools/gen_presets.py from the shared benchmarks/boileau2015_aortic_bifurcation")
    w("# data (parameters.csv, inflow_fourier_coefficients.csv); see README.md beside this file.")
    w("#")
    w("# Tube law of the benchmark: p = p0 + (beta_B/A0)(sqrt(A) - sqrt(A0)), beta_B = (4/3) sqrt(pi) E h,")
    w("# A0 = pi r0^2 at the reference pressure p0. In pulsescope's law p = p_ext + beta (sqrt(A) - sqrt(A0))")
    w("# this is p_ext_pa = p0 and beta = sqrt(pi) E h / ((1 - nu^2) A0) with nu = 1/2, which the loader")
    w("# computes from young_modulus_pa and wall_thickness_m (beta/A0 column of parameters.csv:")
    w("# aorta %s Pa/m, iliacs %s Pa/m)." % (par["aorta"]["beta_over_A0_Pa_per_m"],
                                              par["iliac_left"]["beta_over_A0_Pa_per_m"]))
    w("# Friction: zeta = 9 as openBF's model of this case (not confirmed from the paper).")
    w("")
    w('name = "boileau-aortic-bifurcation"')
    w('description = "Boileau et al. 2015 benchmark 4: abdominal aorta and iliac bifurcation with RCR outlets"')
    w("sources = [")
    w('  "Boileau et al. (2015) IJNMBE 31(10) e02732, doi:10.1002/cnm.2732, benchmark 4 (after Xiao, Alastruey & Figueroa 2014)",')
    w('  "inflow: STARFiSh AoBifInflow (Fredf10/starfish_networkReduction_tmp @ 266211a1, starfish/NetworkLib/classBoundaryConditions.py)",')
    w('  "geometry, wall and RCR: openBF models/boileau2015/ibif/ibif.yaml (INSIGNEO/openBF @ 0376f4dc), junch96/python-imepementation-of-artery main.py, svOneDSolver tests/cases/bifurcation_RCR.in",')
    w('  "reference curves: the paper supplement (3D Xiao et al.; 1D FV), copied as ref_*.csv",')
    w("]")
    w('groups = ["aorta", "iliacs"]')
    w("")
    w("[blood]")
    w("rho_kg_m3 = 1060.0")
    w("mu_pa_s = 4.0e-3")
    w("zeta = 9.0")
    w("")
    write_fourier(w, rows, "m3_s", 1.1)
    w("")
    w("[solver]")
    w("order = 3")
    w("elements_per_m = 50.0")
    w("cfl = 0.9")
    w('init = "windkessel"')
    w("periodic_tolerance = 1e-3")
    w("max_cycles = 30")
    w("samples_per_cycle = 1100")
    w("# the reference locations besides the midpoints: the distal end of the aorta")
    w("probes = [{ artery = 1, fraction = 1.0 }]")
    for vid, key, name, extra in [
        (1, "aorta", "abdominal aorta", ["daughters = [2, 3]"]),
        (2, "iliac_left", "left iliac", ["parent = 1"]),
        (3, "iliac_right", "right iliac", ["parent = 1"]),
    ]:
        p = par[key]
        r0 = float(p["radius_r0_m"])
        w("")
        w("[[artery]]")
        w("id = %d" % vid)
        w("name = %s" % q(name))
        w("group = %s" % q("aorta" if vid == 1 else "iliacs"))
        w("length_m = %s" % f(p["length_m"]))
        w("# pi r0^2, r0 = %s m at p0" % p["radius_r0_m"])
        w("a0_m2 = %s" % f(math.pi * r0 * r0))
        w("young_modulus_pa = %s" % f(p["young_modulus_E_Pa"]))
        w("wall_thickness_m = %s" % f(p["wall_thickness_h_m"]))
        w("p_ext_pa = %s" % f(p["p0_Pa"]))
        for e in extra:
            w(e)
        if vid != 1:
            w("r1_pa_s_per_m3 = %s" % f(p["R1_Pa_s_per_m3"]))
            w("c_m3_per_pa = %s" % f(p["C_m3_per_Pa"]))
            w("r2_pa_s_per_m3 = %s" % f(p["R2_Pa_s_per_m3"]))
            w("p_venous_pa = %s" % f(p["p_out_Pa"]))
    with open(os.path.join(dst, "preset.toml"), "w") as fh:
        fh.write("\n".join(L) + "\n")
    for a, b in [
        ("ref_3D_aorta_mid.csv", "ref_3D_aorta_mid.csv"),
        ("ref_3D_aorta_junction.csv", "ref_3D_aorta_junction.csv"),
        ("ref_3D_iliac_mid.csv", "ref_3D_iliac_mid.csv"),
        ("ref_FV1D_aorta_mid_lastcycle.csv", "ref_FV1D_aorta_mid.csv"),
        ("ref_FV1D_aorta_junction_lastcycle.csv", "ref_FV1D_aorta_junction.csv"),
        ("ref_FV1D_iliac_mid_lastcycle.csv", "ref_FV1D_iliac_mid.csv"),
        ("ref_summary.csv", "ref_summary.csv"),
        ("inflow_fourier_coefficients.csv", "inflow_fourier_coefficients.csv"),
        ("inflow_fourier_sampled_1ms.csv", "inflow_fourier_sampled_1ms.csv"),
        ("parameters.csv", "parameters.csv"),
    ]:
        copy(os.path.join(src, a), os.path.join(dst, b))
    write_readme(src, dst, "ref_FV1D_*_lastcycle.csv were renamed ref_FV1D_*.csv (same content).")


def write_readme(src, dst, note):
    with open(os.path.join(src, "README.md")) as fh:
        text = fh.read()
    with open(os.path.join(dst, "README.md"), "w") as fh:
        fh.write("<!-- Copied by tools/gen_presets.py from the project's shared data folder %s/README.md. -->\n"
                 % os.path.relpath(src, DATA))
        fh.write("<!-- Files here: preset.toml (generated) and CSV copies of that folder. %s -->\n\n" % note)
        fh.write(text)


def gen_single(folder, dst_name, name, desc, title, zeta, zeta_note, unit, fourier_extra, sources,
               refs):
    src = os.path.join(DATA, "benchmarks", folder)
    dst = os.path.join(OUT, "benchmarks", dst_name)
    os.makedirs(dst, exist_ok=True)
    p = read_csv(os.path.join(src, "parameters.csv"))[0]
    rows = fourier_rows(os.path.join(src, "inflow_fourier_coefficients.csv"))
    period = {"boileau2015_common_carotid": 1.1, "boileau2015_upper_thoracic_aorta": 0.955}[folder]
    L = []
    w = L.append
    w("# pulsescope preset: %s" % title)
    w("# GENERATED by tools/gen_presets.py from the shared benchmarks/%s data" % folder)
    w("# (parameters.csv, inflow_fourier_coefficients.csv); see README.md beside this file.")
    w("#")
    w("# Tube law of the benchmark: p = p0 + (beta_B/A0)(sqrt(A) - sqrt(A0)), beta_B = (4/3) sqrt(pi) E h,")
    w("# A0 = pi r0^2 at p0: here p_ext_pa = p0 and the loader computes beta = sqrt(pi) E h/((1 - nu^2) A0),")
    w("# nu = 1/2, from young_modulus_pa and wall_thickness_m (parameters.csv: beta/A0 = %s Pa/m)."
      % p["beta_over_A0_Pa_per_m"])
    for line in zeta_note:
        w("# " + line)
    w("")
    w("name = %s" % q(name))
    w("description = %s" % q(desc))
    w("sources = [")
    for s in sources:
        w("  %s," % q(s))
    w("]")
    w('groups = ["vessel"]')
    w("")
    w("[blood]")
    w("rho_kg_m3 = 1060.0")
    w("mu_pa_s = 4.0e-3")
    w("zeta = %s" % f(zeta))
    w("")
    write_fourier(w, rows, unit, period, fourier_extra)
    w("")
    w("[solver]")
    w("order = 3")
    w("elements_per_m = 50.0")
    # AB2 is only weakly stable for the weakly damped modes of the single-vessel cases:
    # at 0.9 of the stability limit the upper thoracic aorta drifts from cycle to cycle.
    w("cfl = %s" % ("0.7" if "thoracic" in name else "0.9"))
    w('init = "windkessel"')
    w("periodic_tolerance = 1e-3")
    w("max_cycles = 30")
    w("samples_per_cycle = %d" % round(period * 1000))
    r0 = float(p["radius_r0_m"])
    w("")
    w("[[artery]]")
    w("id = 1")
    w("name = %s" % q(p["vessel"].replace("_", " ")))
    w('group = "vessel"')
    w("length_m = %s" % f(p["length_m"]))
    w("# pi r0^2, r0 = %s m at p0" % p["radius_r0_m"])
    w("a0_m2 = %s" % f(math.pi * r0 * r0))
    w("young_modulus_pa = %s" % f(p["young_modulus_E_Pa"]))
    w("wall_thickness_m = %s" % f(p["wall_thickness_h_m"]))
    w("p_ext_pa = %s" % f(p["p0_Pa"]))
    w("r1_pa_s_per_m3 = %s" % f(p["R1_Pa_s_per_m3"]))
    w("c_m3_per_pa = %s" % f(p["C_m3_per_Pa"]))
    w("r2_pa_s_per_m3 = %s" % f(p["R2_Pa_s_per_m3"]))
    w("p_venous_pa = %s" % f(p["p_out_Pa"]))
    with open(os.path.join(dst, "preset.toml"), "w") as fh:
        fh.write("\n".join(L) + "\n")
    for a, b in refs + [
        ("ref_summary.csv", "ref_summary.csv"),
        ("inflow_fourier_coefficients.csv", "inflow_fourier_coefficients.csv"),
        ("inflow_fourier_sampled_1ms.csv", "inflow_fourier_sampled_1ms.csv"),
        ("parameters.csv", "parameters.csv"),
    ]:
        copy(os.path.join(src, a), os.path.join(dst, b))
    write_readme(src, dst, "ref_FV1D_mid_lastcycle.csv was renamed ref_FV1D_mid.csv (same content).")


def gen_cca():
    gen_single(
        "boileau2015_common_carotid", "common_carotid", "boileau-common-carotid",
        "Boileau et al. 2015 benchmark 2: common carotid artery with an RCR outlet",
        "Boileau et al. (2015) benchmark 2, common carotid artery (single vessel + RCR).",
        2.0,
        ["Friction: zeta = 2 (Poiseuille, f = -8 pi mu u), as openBF's model of this case; the FV",
         "reference's mean inlet-outlet pressure drop (87.7 Pa) fits zeta of about 2."],
        "ml_s",
        ["# the coefficients are in ml/s (the loader converts to m^3/s)"],
        ["Boileau et al. (2015) IJNMBE 31(10) e02732, doi:10.1002/cnm.2732, benchmark 2 (after Xiao et al. 2014)",
         "inflow: STARFiSh CCAInflow (Fredf10/starfish_networkReduction_tmp @ 266211a1, starfish/NetworkLib/classBoundaryConditions.py)",
         "geometry, wall and RCR: openBF models/boileau2015/cca/cca.yaml (INSIGNEO/openBF @ 0376f4dc), junch96/python-imepementation-of-artery main.py",
         "reference curves: the paper supplement (3D; 1D FV), copied as ref_*.csv"],
        [("ref_3D_mid.csv", "ref_3D_mid.csv"), ("ref_FV1D_mid_lastcycle.csv", "ref_FV1D_mid.csv")],
    )


def gen_uta():
    gen_single(
        "boileau2015_upper_thoracic_aorta", "upper_thoracic_aorta", "boileau-upper-thoracic-aorta",
        "Boileau et al. 2015 benchmark 3: upper thoracic aorta with an RCR outlet",
        "Boileau et al. (2015) benchmark 3, upper thoracic aorta (single vessel + RCR).",
        9.0,
        ["Friction: zeta = 9 as openBF's model of this case (the paper's choice not confirmed).",
         "r0 = 1.2e-2 m and h = 1.2e-3 m are derived from openBF's zero-pressure values and the FV",
         "reference's p-r slope (see README.md), not read from a source directly."],
        "velocity_m_s",
        ["# the series is the inlet VELOCITY [m/s]; Q = U * pi inlet_radius_m^2 with STARFiSh's inlet",
         "# radius 0.0126 m (A_in = 4.98759e-4 m^2; openBF's table uses 5.0e-4 m^2, 0.249 % more)",
         "inlet_radius_m = 0.0126"],
        ["Boileau et al. (2015) IJNMBE 31(10) e02732, doi:10.1002/cnm.2732, benchmark 3",
         "inflow: STARFiSh AortaInflow (Fredf10/starfish_networkReduction_tmp @ 266211a1, starfish/NetworkLib/classBoundaryConditions.py), velocity times pi (0.0126 m)^2",
         "geometry, wall and RCR: openBF models/boileau2015/uta/uta.yaml (INSIGNEO/openBF @ 0376f4dc)",
         "reference curves: the paper supplement (3D; 1D FV), copied as ref_*.csv"],
        [("ref_3D_mid.csv", "ref_3D_mid.csv"), ("ref_FV1D_mid_lastcycle.csv", "ref_FV1D_mid.csv")],
    )


# ---------------------------------------------------------------------------------------------
# ADAN56 (openBF's table of Boileau 2015 benchmark 6)
# ---------------------------------------------------------------------------------------------

# openBF / Avolio (1980) empirical wall thickness, R0 in metres:
# h0 = R0 (a exp(b R0) + c exp(d R0)), a = 0.2802, b = -5.053 cm^-1, c = 0.1324, d = -0.1114 cm^-1
AH, BH, CH, DH = 0.2802, -5.053e2, 0.1324, -0.1114e2


def h0_avolio(r0):
    return r0 * (AH * math.exp(BH * r0) + CH * math.exp(DH * r0))


def beta_adan(r0, e):
    """beta [Pa/m] of p = Pext + beta (sqrt(A) - sqrt(A0)) equivalent to openBF's
    p = Pext + beta_o (sqrt(A/A0) - 1), beta_o = sqrt(pi/A0) h0 E/(1 - nu^2), nu = 1/2:
    beta = beta_o / sqrt(A0) = sqrt(pi) h0 E / ((1 - nu^2) A0)."""
    a0 = math.pi * r0 * r0
    return math.sqrt(math.pi) * h0_avolio(r0) * e / (0.75 * a0)


def adan_group(label):
    l = label
    if l.startswith(("aortic_arch", "thoracic_aorta", "abdominal_aorta")):
        return "aorta"
    side = "R" if "_R" in l else ("L" if "_L" in l else None)
    if l.startswith(("common_carotid", "external_carotid", "internal_carotid", "vertebral",
                     "brachiocephalic", "subclavian")):
        return "head & shoulders"
    if l.startswith(("axillary", "brachial", "radial", "ulnar", "common_interosseous",
                     "posterior_interosseous")):
        return "right upper limb" if side == "R" else "left upper limb"
    if l.startswith(("common_iliac", "external_iliac", "internal_iliac", "femoral", "profunda",
                     "popliteal", "anterior_tibial", "tibiofibular", "posterior_tibial")):
        return "right lower limb" if side == "R" else "left lower limb"
    return "organs"


ADAN_GROUPS = ["aorta", "head & shoulders", "right upper limb", "left upper limb", "organs",
               "left lower limb", "right lower limb"]


def gen_adan56():
    src = os.path.join(DATA, "benchmarks", "boileau2015_adan56")
    dst = os.path.join(OUT, "benchmarks", "adan56")
    os.makedirs(dst, exist_ok=True)
    rows = read_csv(os.path.join(src, "openbf_adan56_network_parameters.csv"))
    inflow = read_csv(os.path.join(src, "inflow_openbf_adan56_inlet.csv"))
    rho, mu, zeta = 1060.0, 4.0e-3, 9.0
    t = [float(r["time_s"]) for r in inflow]
    qv = [float(r["Q_m3_per_s"]) for r in inflow]
    period = t[-1]
    qmean = sum(0.5 * (qv[i] + qv[i + 1]) * (t[i + 1] - t[i]) for i in range(len(t) - 1)) / period

    # nominal resistance by series/parallel reduction over the node graph (a tree here)
    by_sn = {}
    for i, r in enumerate(rows):
        by_sn.setdefault(int(r["sn"]), []).append(i)
    r_seg, r_term = {}, {}
    for i, r in enumerate(rows):
        L_ = float(r["L_m"])
        rp, rd = float(r["Rp_m"]), float(r["Rd_m"])
        sp, sd = math.sqrt(math.pi) * rp, math.sqrt(math.pi) * rd
        integ = L_ / sp ** 4 if rp == rd else L_ / (3 * (sd - sp)) * (sp ** -3 - sd ** -3)
        r_seg[i] = 2 * (zeta + 2) * math.pi * mu * integ
        if r["outlet"]:
            r_term[i] = float(r["R1_Pa_s_per_m3"]) + float(r["R2_Pa_s_per_m3"])
    children = {i: by_sn.get(int(r["tn"]), []) for i, r in enumerate(rows)}
    root = [i for i, r in enumerate(rows) if r["sn"] == "1"][0]
    r_total = tree_resistance(root, children, r_seg, r_term)
    c_periph = sum(float(r["C_m3_per_Pa"]) for r in rows if r["outlet"])

    L = []
    w = L.append
    w("# pulsescope preset: ADAN56 (Blanco et al. 56-artery systemic model), Boileau et al. (2015)")
    w("# benchmark 6, in openBF's parameterisation (77 segments, 31 wk3 outlets).")
    w("# GENERATED by tools/gen_presets.py from the shared benchmarks/boileau2015_adan56 data")
    w("# (openbf_adan56_network_parameters.csv, inflow_openbf_adan56_inlet.csv); see README.md here.")
    w("#")
    w("# Topology by start/end node numbers (sn/tn) as in openBF; node 1 is the inlet.")
    w("# Ids 1..77 are the table's row order; names are openBF's labels.")
    w("# Geometry: the reference radius tapers linearly from Rp (inlet) to Rd (outlet), so")
    w("# a0_in_m2 = pi Rp^2 and a0_out_m2 = pi Rd^2 (pulsescope tapers sqrt(A0) linearly too).")
    w("# Wall: E is given, h0 is not, so openBF's empirical thickness is used (Avolio 1980):")
    w("#   h0(R0) = R0 (a exp(b R0) + c exp(d R0)), a = 0.2802, b = -5.053 /cm, c = 0.1324, d = -0.1114 /cm")
    w("# Tube law: openBF's p = Pext + beta_o (sqrt(A/A0) - 1), beta_o = sqrt(pi/A0) h0 E/(1 - nu^2),")
    w("# nu = 1/2, is pulsescope's p = p_ext + beta (sqrt(A) - sqrt(A0)) with")
    w("#   beta(x) = sqrt(pi) h0(R0(x)) E / ((1 - nu^2) A0(x)),")
    w("# sampled along x (beta_table, spacing <= 2 cm) where the vessel tapers, uniform elsewhere.")
    w("# p_ext_pa = Pext = 10 kPa: in openBF the pressure at the reference area.")
    w("# Blood: rho = 1060 kg/m^3, mu = 4e-3 Pa s (openBF). zeta = 9: our choice, as in Boileau's")
    w("# other openBF cases (the ADAN56 model's own profile was not seen).")
    w("# Outlets: openBF's explicit wk3 R1, C, R2; venous pressure 0.")
    w("# Nominal numbers (printed by tools/gen_presets.py):")
    w("#   inflow cycle mean (piecewise linear)        = %.6e m^3/s = %.3f ml/s" % (qmean, qmean / ML))
    w("#   total resistance (series/parallel)          = %.6e Pa s/m^3" % r_total)
    w("#   mean pressure R_total * Qmean                = %.2f Pa = %.2f mmHg (gauge, venous 0)"
      % (r_total * qmean, r_total * qmean / PA_PER_MMHG))
    w("#   sum of the outlet compliances               = %.4e m^3/Pa = %.3f ml/mmHg"
      % (c_periph, c_periph / ML * PA_PER_MMHG))
    w("")
    w('name = "adan56"')
    w('description = "ADAN56 arterial network (Blanco et al.), Boileau et al. 2015 benchmark 6, openBF parameters"')
    w("sources = [")
    w('  "Boileau et al. (2015) IJNMBE 31(10) e02732, doi:10.1002/cnm.2732, benchmark 6 (ADAN56 of Blanco et al.)",')
    w('  "network and inflow: openBF models/boileau2015/adan56/adan56.yaml and adan56_inlet.dat (INSIGNEO/openBF @ 0376f4dc)",')
    w('  "wall thickness law: openBF src/vessel.jl (Avolio 1980 empirical h0(R0))",')
    w("]")
    w("groups = [" + ", ".join(q(g) for g in ADAN_GROUPS) + "]")
    w("")
    w("[blood]")
    w("rho_kg_m3 = %s" % f(rho))
    w("mu_pa_s = %s" % f(mu))
    w("zeta = %s" % f(zeta))
    w("")
    w("[inflow.table]")
    w("# openBF adan56_inlet.dat: piecewise-linear aortic-root flow, T = 1.0 s (values as given)")
    w("period_s = %s" % f(period))
    w("t_s = %s" % farr(t))
    w("q_m3_s = %s" % farr(qv))
    w("")
    w("[solver]")
    w("order = 3")
    w("elements_per_m = 13.0")
    w("cfl = 0.9")
    w('init = "windkessel"')
    w("periodic_tolerance = 1e-3")
    w("max_cycles = 20")
    w("samples_per_cycle = 100")
    for i, r in enumerate(rows):
        L_ = float(r["L_m"])
        rp, rd = float(r["Rp_m"]), float(r["Rd_m"])
        e = float(r["E_Pa"])
        assert not r["h0_m"]
        w("")
        w("[[artery]]")
        w("id = %d" % (i + 1))
        w("name = %s" % q(r["label"]))
        w("group = %s" % q(adan_group(r["label"])))
        w("sn = %s" % r["sn"])
        w("tn = %s" % r["tn"])
        w("length_m = %s" % f(L_))
        if rp == rd:
            w("# R0 = %s m, h0 = %.6e m" % (r["Rp_m"], h0_avolio(rp)))
            w("a0_m2 = %s" % f(math.pi * rp * rp))
            w("beta_pa_per_m = %s" % f(beta_adan(rp, e)))
        else:
            w("# Rp = %s m, Rd = %s m, E = %s Pa" % (r["Rp_m"], r["Rd_m"], r["E_Pa"]))
            w("a0_in_m2 = %s" % f(math.pi * rp * rp))
            w("a0_out_m2 = %s" % f(math.pi * rd * rd))
            n = max(3, math.ceil(L_ / 0.02) + 1)
            xs = [L_ * k / (n - 1) for k in range(n)]
            bs = [beta_adan(rp + (rd - rp) * x / L_, e) for x in xs]
            w("beta_table = { x_m = %s, beta_pa_per_m = %s }" % (farr(xs), farr(bs)))
        w("p_ext_pa = %s" % f(r["Pext_Pa"]))
        if r["outlet"]:
            assert r["outlet"] == "wk3"
            w("r1_pa_s_per_m3 = %s" % f(r["R1_Pa_s_per_m3"]))
            w("c_m3_per_pa = %s" % f(r["C_m3_per_Pa"]))
            w("r2_pa_s_per_m3 = %s" % f(r["R2_Pa_s_per_m3"]))
            w("p_venous_pa = 0.0")
    with open(os.path.join(dst, "preset.toml"), "w") as fh:
        fh.write("\n".join(L) + "\n")
    for a in ["openbf_adan56_network_parameters.csv", "inflow_openbf_adan56_inlet.csv"]:
        copy(os.path.join(src, a), os.path.join(dst, a))
    write_readme(src, dst, "")
    return dict(qmean=qmean, r_total=r_total, p_mean=r_total * qmean / PA_PER_MMHG,
                c_periph=c_periph / ML * PA_PER_MMHG)


# ---------------------------------------------------------------------------------------------
# Stent stand-in (Formaggia et al. 2003 data not found)
# ---------------------------------------------------------------------------------------------

def gen_stent():
    rho, mu, zeta = 1060.0, 4.0e-3, 9.0
    length = 0.15
    r0 = 0.01
    a0 = math.pi * r0 * r0
    e0, h = 400e3, 1.0e-3
    beta0 = math.sqrt(math.pi) * e0 * h / (0.75 * a0)
    c = c0(beta0, a0, rho)
    k = 100.0
    steep = 200.0
    t_pulse, q_peak, period = 0.08, 100.0e-6, 1.0
    ts = [round(0.001 * i, 3) for i in range(int(round(t_pulse / 0.001)) + 1)]
    qs = [q_peak * math.sin(math.pi * ti / t_pulse) for ti in ts]
    qs[-1] = 0.0
    ts.append(period)
    qs.append(0.0)
    z = z0(beta0, a0, rho)
    L = []
    w = L.append
    w("# pulsescope preset: vascular prosthesis (stent) in a straight vessel, a STAND-IN for the")
    w("# Formaggia, Lamponi & Quarteroni (2003) test that Brault et al. (2017) reproduce in their")
    w("# figure 7a (l0 = 0.15 m, E_stent = 100 E0 on the middle third, steep but smooth transition).")
    w("# The Formaggia data (radius, E0, h, pulse, outlet, transition law, P/M/D positions) were NOT")
    w("# found (see the shared benchmarks/formaggia2003_stent/README.md). This preset follows the")
    w("# shape of the Nektar++ analogue (VariableMatPropTest.xml: logistic stiffening of the middle")
    w("# third, kappa = 100, a half-sine inlet pulse, a non-reflecting outlet) in physiological SI")
    w("# values of our own choosing:")
    w("#   L = 0.15 m, r0 = 1 cm (A0 = %.5e m^2), E0 = 400 kPa, h = 1 mm," % a0)
    w("#   beta0 = sqrt(pi) E0 h / ((1 - nu^2) A0) = %.6e Pa/m (nu = 1/2), c0 = %.3f m/s," % (beta0, c))
    w("#   Z0 = rho c0 / A0 = %.4e Pa s/m^3;" % z)
    w("#   stent on [0.05, 0.10] m with beta = 100 beta0 (E_stent = 100 E0, c0 x 10), logistic")
    w("#   transitions of steepness k = %s /m (width about 1/(2k) = %.1f mm);" % (f(steep), 500.0 / steep))
    w("#   inlet: one half-sine flow pulse of %s ml/s peak and %s s duration (about %.1f kPa"
      % (f(q_peak / ML), f(t_pulse), z * q_peak / 1000))
    w("#   through Z0), tabulated every 1 ms, then rest until T = %s s;" % f(period))
    w("#   outlet: non-reflecting (reflection = 0); p_ext = 0 and rest at p = 0.")
    w("# Monitoring points P, M, D: the centres of the three thirds (fractions 1/6, 1/2, 5/6).")
    w("")
    w('name = "stent"')
    w('description = "Stand-in for the Formaggia et al. 2003 stent test: straight vessel, middle third 100x stiffer, half-sine inlet pulse"')
    w("sources = [")
    w('  "Brault, Dumas & Lucor (2017) doi:10.1002/cnm.2859, section on the vascular prosthesis, figure 7a: l0 = 0.15 m, E_stent = 100 E0, middle third",')
    w('  "Nektar++ PulseWaveSolver Tests/VariableMatPropTest.xml (sasobadovinac/Nektar @ 330d49bc): shape of the logistic stiffening, half-sine pulse, non-reflecting outlet",')
    w('  "all numerical values: pulsescope stand-in (the Formaggia et al. 2003 data were not found)",')
    w("]")
    w('groups = ["vessel"]')
    w("")
    w("[blood]")
    w("rho_kg_m3 = %s" % f(rho))
    w("mu_pa_s = %s" % f(mu))
    w("zeta = %s" % f(zeta))
    w("")
    w("[inflow.table]")
    w("period_s = %s" % f(period))
    w("t_s = %s" % farr(ts))
    w("q_m3_s = %s" % farr(qs))
    w("")
    w("[solver]")
    w("order = 3")
    w("# fine enough for the 2.5 mm transitions and the 10x faster waves in the stent")
    w("elements_per_m = 200.0")
    w("cfl = 0.9")
    w('init = "plain"')
    w("periodic_tolerance = 1e-3")
    w("max_cycles = 2")
    w("samples_per_cycle = 1000")
    w("probes = [")
    w("  { artery = 1, fraction = %s }," % f(1.0 / 6.0))
    w("  { artery = 1, fraction = 0.5 },")
    w("  { artery = 1, fraction = %s }," % f(5.0 / 6.0))
    w("]")
    w("")
    w("[[artery]]")
    w("id = 1")
    w('name = "stented artery"')
    w('group = "vessel"')
    w("length_m = %s" % f(length))
    w("a0_m2 = %s" % f(a0))
    w("beta_logistic = { beta0_pa_per_m = %s, factor = %s, x1_m = 0.05, x2_m = 0.1, k_per_m = %s }"
      % (f(beta0), f(k), f(steep)))
    w("reflection = 0.0")
    with open(os.path.join(OUT, "stent.toml"), "w") as fh:
        fh.write("\n".join(L) + "\n")
    return dict(beta0=beta0, c0=c, z0=z)


# Modelling variants of the two network55 readings, for studies outside the shipped set (the
# comparison document scores the built-in networks only): the table's beta (`t`) and the
# paper's formula (`p`) with other peripheral compliances, R1 matched at the
# operating pressure (explicit windkessels), a venous pressure of 10 mmHg, and the Stevens
# exponent 9 or 17. `t-c0.25` and `p-c0.5` are the built-in networks themselves.
def network55_study_variants():
    base_t = dict(NETWORK55_VARIANTS["network55"])
    base_p = dict(NETWORK55_VARIANTS["network55-paper-beta"])
    out = {}
    for c in [0.25, 0.75, 1.5]:
        out["t-c%g" % c] = ("network55" if c == base_t["c_periph"] else None, dict(base_t, c_periph=c))
    for c in [0.25, 0.5, 0.75, 1.5]:
        out["p-c%g" % c] = ("network55-paper-beta" if c == base_p["c_periph"] else None,
                            dict(base_p, c_periph=c))
    for tag, b in [("t", base_t), ("p", base_p)]:
        out[tag + "-r1op"] = (None, dict(b, r1="operating"))
        out[tag + "-pv10"] = (None, dict(b, p_venous=10.0))
        out[tag + "-n9"] = (None, dict(b, n=9))
        out[tag + "-n17"] = (None, dict(b, n=17))
    return out


def gen_variants(out_dir):
    for file, (name, v) in network55_study_variants().items():
        nums = gen_network55(name or file, out_dir, v, explicit=(v["r1"] != "a0"))
        if name:
            os.replace(os.path.join(out_dir, name + ".toml"), os.path.join(out_dir, file + ".toml"))
        print("%-8s resistance scale %.6g, compliance at the operating pressure: 1D %.3f + "
              "peripheral %.2f = %.3f ml/mmHg" % (file, nums["s"], nums["c_net_op_ml"],
                                                    v["c_periph"], nums["c_total_op_ml"]))


# The tube-law reading scan of issue 19 (tools/tube_law_scan.sh): beta = K x the table's beta
# on every artery, times the pressure p_ext at which the tube law reaches A0 (p_ext_pa on every
# artery), outlets by the built-in rule (R1 = Z0, R_T from rt, resistances scaled to a 95 mmHg
# nominal mean). One peripheral compliance for every reading, 0.5 ml/mmHg: a fixed total
# compliance cannot be met by the soft readings (their 1D part alone exceeds 3 ml/mmHg at the
# operating pressure), and a fixed peripheral part keeps the outlets' RC time
# R_total C_periph (R_total is 95 mmHg / 100 ml/s in every reading) the same, so that the
# readings differ in the 1D tree alone. 0.5 is the paper-beta network's own value.
SCAN_BETA = [1.0, 1.25, 1.53, 2.0, 2.66]
SCAN_P_EXT_MMHG = [0.0, 80.0, 95.0]
SCAN_C_PERIPH = 0.5


def scan_readings():
    """The 19 readings: tag -> (built-in name or None, variant)."""
    out = {}
    base = dict(NETWORK55_VARIANTS["network55"], c_periph=SCAN_C_PERIPH)
    for k in SCAN_BETA:
        for pe in SCAN_P_EXT_MMHG:
            tag = "beta%g-pext%g" % (k, pe)
            note = [
                "Reading %s of the tube-law scan (issue 19, tools/tube_law_scan.sh):" % tag,
                "  beta = %g x the table's beta on every artery; the tube law reaches A0 at" % k,
                "  p_ext = %g mmHg (p_ext_pa on every artery, p = p_ext + beta (sqrt(A) - sqrt(A0)));" % pe,
                "  outlets by the built-in rule recalibrated to a %g mmHg nominal mean; the scan's" % TARGET_MMHG,
                "  peripheral compliance %g ml/mmHg (the same for every reading)." % SCAN_C_PERIPH,
                "",
            ]
            desc = ("55 main systemic arteries (Sherwin et al. 2003), tube-law reading: beta = %g x "
                    "the table's, A0 at %g mmHg; Stevens inflow, reflection-matched RCR outlets "
                    "recalibrated to %g mmHg" % (k, pe, TARGET_MMHG))
            out[tag] = (None, dict(base, beta_factor=k, p_ext_mmhg=pe, note=note, description=desc))
    # The former default (network55 with peripheral compliance 0.25 ml/mmHg, as it was when the
    # scan was run) and the paper-beta network; the default network55 of today is beta1-pext0.
    former = dict(NETWORK55_VARIANTS["network55"], c_periph=0.25)
    former_note = [
        "Reading network55-c0.25 of the tube-law scan (issue 19, tools/tube_law_scan.sh): the",
        "  built-in network55 as it was before the scan chose its reading (peripheral compliance",
        "  0.25 ml/mmHg instead of 0.5; everything else as network55, i.e. beta1-pext0).",
        "",
    ]
    former = dict(former, note=former_note,
                  description="network55 as it was before the tube-law scan (peripheral "
                              "compliance 0.25 ml/mmHg)")
    for name, b, builtin in [("network55-c0.25", former, None),
                             ("network55-paper-beta", NETWORK55_VARIANTS["network55-paper-beta"],
                              "network55-paper-beta")]:
        out[name] = (builtin, b)
        note = [
            "Variant %s-rt of the tube-law scan (issue 19, tools/tube_law_scan.sh): %s with" % (name, name),
            "every terminal's EFFECTIVE reflection coefficient (R1 + R2 - Z_op)/(R1 + R2 + Z_op)",
            "held at the table's rt. Z_op = rho c(A)/A of the terminal segment at its outlet, with the",
            "tube law at the steady mean pressure of its midpoint. R1 + R2 = Z_op (1 + rt)/(1 - rt),",
            "R1 = Z0 (as the built-in rule), C shared as the built-in rule (total %g ml/mmHg, in" % b["c_periph"],
            "proportion to 1/(R1 + R2)); no resistance scale, so the venous pressure keeps the nominal",
            "mean R_total Qmean + p_venous at %g mmHg (a fixed point: Z_op depends on the pressures)." % TARGET_MMHG,
            "",
        ]
        desc = ("%s with every terminal's effective reflection coefficient at the operating "
                "pressure held at the table's Rt (venous pressure keeps the %g mmHg mean)"
                % (name, TARGET_MMHG))
        out[name + "-rt"] = (None, dict(b, rt_held=True, note=note, description=desc))
    return out


def gen_tube_law_scan(out_dir):
    """Writes the 19 reading presets into out_dir and prints each reading's derived numbers."""
    print("%-28s %6s %5s %10s %8s %8s %8s %8s" % ("reading", "beta x", "p_ext", "scale", "C1D op",
                                               "C tot", "Rt_eff", "p_v"))
    for tag, (name, v) in scan_readings().items():
        nums = gen_network55(name or tag, out_dir, v, explicit=bool(v.get("rt_held")))
        if name != tag and name:
            os.replace(os.path.join(out_dir, name + ".toml"), os.path.join(out_dir, tag + ".toml"))
        m = network55_model(v)
        if v.get("rt_held"):
            r_term, pv = rt_held_outlets(m, v)
        else:
            r_term = {i: m["s"] * m["r_t"][i] for i in m["terminals"]}
            pv = v["p_venous"] * PA_PER_MMHG
        print("%-28s %6g %5g %10s %8.3f %8.3f %8.4f %8.2f"
              % (tag, v.get("beta_factor", 1.0) if v["beta"] == "table" else float("nan"),
                 v.get("p_ext_mmhg", 0.0), "-" if v.get("rt_held") else repr(m["s"]),
                 nums["c_net_op_ml"], nums["c_net_op_ml"] + v["c_periph"],
                 effective_rt(m, r_term, pv), pv / PA_PER_MMHG))


def main():
    global DATA, OUT
    args = sys.argv[1:]
    if "--tube-law-scan" in args:
        i = args.index("--tube-law-scan")
        if i + 1 >= len(args):
            sys.exit("--tube-law-scan needs a directory")
        gen_tube_law_scan(args[i + 1])
        return
    if "--variants" in args:
        i = args.index("--variants")
        if i + 1 >= len(args):
            sys.exit("--variants needs a directory")
        gen_variants(args[i + 1])
        return
    if "--out" in args:
        i = args.index("--out")
        if i + 1 >= len(args):
            sys.exit("--out needs a directory")
        OUT = args[i + 1]
        del args[i:i + 2]
    if args:
        DATA = args[0]
    os.makedirs(os.path.join(OUT, "benchmarks"), exist_ok=True)
    n55 = gen_network55()
    n55p = gen_network55("network55-paper-beta")
    gen_bifurcation()
    gen_cca()
    gen_uta()
    adan = gen_adan56()
    st = gen_stent()
    for title, nums in [("network55", n55), ("network55-paper-beta", n55p), ("adan56", adan),
                        ("stent", st)]:
        print(title + ":")
        for k, v in nums.items():
            print("  %-14s %r" % (k, v))


if __name__ == "__main__":
    main()
