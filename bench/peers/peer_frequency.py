"""The vehicle's frequency loop in numpy, from the equations of docs/vehicle.md
and docs/track.md (not a port of the C++): the closed loop of eqs 3.4.2-3.4.5
at every frequency of the log grid, the track PSDs of eqs 3.4.6-3.4.7 with the
wheelset delays as phase factors, the output PSDs of eq 3.4.11 and their rms
by the trapezoid rule in ln f. Two ways to the transfer functions:

  direct: the complex 15x15 system Z(jw) x = r(jw) of eq 3.4.5, solved for
          every frequency at once (np.linalg.solve on the stacked matrices);
  modal:  the first-order closed loop z' = A z + B q (the actuator's states
          appended) decomposed once by np.linalg.eig, then every frequency by
          broadcasting: x(jw) = V_x diag(1 / (jw - lambda)) V^-1 B q(jw).

Only the car's assembled matrices (M, C, K, BK, BC, BM, D, the stroke,
accelerometer and passenger rows, the delays) come from the C++ exporter.
Internal units in, lbf, s.
"""
import numpy as np

STANDARD_GRAVITY_IN_S2 = 9.80665 / 0.0254
IN_PER_FT = 12.0

# Unit (not zero) on the channels the local controller drives: f1, f2.
LATERAL_CHANNELS = 2
# Output DOF indices (Appendix B order): carbody lateral, yaw, roll.
Y_C, PSI_C, PHI_C = 12, 13, 14


def log_grid(grid):
    """The grid of docs/vehicle.md: `low_points_per_decade` below split_hz,
    `points_per_decade` above, each segment ceil(decades * ppd) equal steps in
    log f (the first segment's start included once)."""
    def segment(lo, hi, ppd, first):
        decades = np.log10(hi / lo)
        n = max(1, int(np.ceil(decades * ppd)))
        i = np.arange(0 if first else 1, n + 1)
        return lo * 10.0 ** (decades * i / n)

    lo, hi, split = grid["f_min_hz"], grid["f_max_hz"], grid["split_hz"]
    if lo < split < hi:
        return np.concatenate([segment(lo, split, grid["low_points_per_decade"], True),
                               segment(split, hi, grid["points_per_decade"], False)])
    return segment(lo, hi, grid["points_per_decade"], True)


def class6_temporal_psds(f_hz, speed_in_s, scale):
    """Alignment and cross-level temporal PSDs (in^2/Hz, one-sided) of the
    thesis' section 3.4a track (eqs 3.4.6, 3.4.7 with its factor 4): A_a = A_v =
    0.00159 in^2-rad/ft, Omega_c = 2 pi / 25 rad/ft, Omega_s = 0.1335 rad/ft;
    S_f(f) = S(2 pi f / v) 2 pi / v (docs/track.md)."""
    roughness = 0.00159 / IN_PER_FT          # in^2-rad/in
    omega_c = 2.0 * np.pi / 25.0 / IN_PER_FT  # rad/in
    omega_s = 0.1335 / IN_PER_FT
    omega = 2.0 * np.pi * f_hz / speed_in_s
    o2, oc2, os2 = omega**2, omega_c**2, omega_s**2
    per_hz = scale * 2.0 * np.pi / speed_in_s
    alignment = roughness * oc2 / (o2 * (o2 + oc2)) * per_hz
    crosslevel = 4.0 * roughness * oc2 / ((o2 + oc2) * (o2 + os2)) * per_hz
    return alignment, crosslevel


def actuator_response(car, w):
    """TF(jw) of section 3.3: ideal 1, lag1 1/(1 + jw/wb), lag2 wn^2/(wn^2 - w^2
    + 2 j xi wn w), wb and wn = 2 pi bandwidth."""
    kind = car["actuator"]
    wb = 2.0 * np.pi * car["bandwidth_hz"]
    if kind == "lag1":
        return 1.0 / (1.0 + 1j * w / wb)
    if kind == "lag2":
        return wb**2 / (wb**2 - w**2 + 2j * car["damping_ratio"] * wb * w)
    return np.ones_like(w, dtype=complex)


def actuator_state_space(car):
    """xi' = a xi + b f_i, f0 = c xi + d f_i of one channel's actuator."""
    kind = car["actuator"]
    wb = 2.0 * np.pi * car["bandwidth_hz"]
    if kind == "lag1":
        return np.array([[-wb]]), np.array([wb]), np.array([1.0]), 0.0
    if kind == "lag2":
        zeta = car["damping_ratio"]
        return (np.array([[0.0, 1.0], [-wb**2, -2.0 * zeta * wb]]), np.array([0.0, wb**2]),
                np.array([1.0, 0.0]), 0.0)
    return np.zeros((0, 0)), np.zeros(0), np.zeros(0), 1.0


def arrays(car):
    """The exporter's JSON lists as numpy arrays."""
    keys = ["M", "C", "K", "BK", "BC", "BM", "D", "delay_s", "stroke_x", "stroke_u",
            "accelerometer", "passenger"]
    out = dict(car)
    out.update({k: np.asarray(car[k], dtype=float) for k in keys})
    return out


def local_gains(car):
    """Eq 3.4.3's Km, Kc of the local controller (section 3.2, docs/vehicle.md
    Appendix B): channel k's command F_k = C_v v_cl,k + C_a a_cl,k, the
    accelerometer over truck k (Kk = 0). Zero for a passive car."""
    km = np.zeros((4, 15))
    kc = np.zeros((4, 15))
    if car["actuator"] != "passive":
        km[:LATERAL_CHANNELS] = car["ca_lbf_s2_in"] * car["accelerometer"]
        kc[:LATERAL_CHANNELS] = car["cv_lbf_s_in"] * car["accelerometer"]
    return km, kc


def track_inputs(car, w):
    """Per input kind (alignment 0, cross-level 1): the generalized track force
    r(jw) = sum_j exp(-j w tau_j) (BK + jw BC - w^2 BM) e_(4 kind + j) (nf x 15)
    and the direct feed of the track into each stroke (nf x 2)."""
    phase = np.exp(-1j * np.outer(w, car["delay_s"]))  # nf x 4
    jw = 1j * w[:, None, None]
    b = car["BK"][None] + jw * car["BC"][None] - (w**2)[:, None, None] * car["BM"][None]
    forces, strokes = [], []
    for kind in range(2):
        cols = slice(4 * kind, 4 * kind + 4)
        forces.append(np.einsum("fdj,fj->fd", b[:, :, cols], phase))
        strokes.append(phase @ car["stroke_u"][:, cols].T)
    return forces, strokes


def output_rows(car):
    """Rows on x of the outputs read as accelerations: front, rear passenger
    points, cg lateral, carbody yaw, roll."""
    unit = np.eye(15)
    return np.vstack([car["passenger"], unit[Y_C], unit[PSI_C], unit[PHI_C]])


def outputs_of_response(car, w, tf, x, stroke_feed):
    """The eleven outputs (nf x 11) of one input kind's response x (nf x 15):
    accelerations -w^2 row.x, strokes stroke_x.x + feed, their rates jw stroke,
    actuator forces f0 = TF (jw C_v - w^2 C_a) a_cl.x (total per truck)."""
    jw = 1j * w[:, None]
    accel = -(w**2)[:, None] * (x @ output_rows(car).T)
    stroke = x @ car["stroke_x"].T + stroke_feed
    if car["actuator"] == "passive":
        force = np.zeros_like(stroke)
    else:
        command = (jw * car["cv_lbf_s_in"] - (w**2)[:, None] * car["ca_lbf_s2_in"])
        force = tf[:, None] * command * (x @ car["accelerometer"].T)
    return np.hstack([accel, stroke, jw * stroke, force])


def responses_direct(car, w, tf, forces):
    """x(jw) of eq 3.4.5, [K - TF D Kk + jw (C - TF D Kc) - w^2 (M - TF D Km)] x =
    r, for both input kinds' r (`forces`) at every frequency at once."""
    km, kc = local_gains(car)
    dkm, dkc = car["D"] @ km, car["D"] @ kc
    t = tf[:, None, None]
    z = (car["K"][None] + 1j * w[:, None, None] * (car["C"][None] - t * dkc[None])
         - (w**2)[:, None, None] * (car["M"][None] - t * dkm[None]))
    rhs = np.stack(forces, axis=2)  # nf x 15 x 2
    x = np.linalg.solve(z, rhs)
    return [x[:, :, 0], x[:, :, 1]]


def closed_loop(car):
    """The first-order closed loop z' = A z + B q, z = [x; x'; xi] (eqs 3.4.2-
    3.4.4 with the actuator's states xi on the lateral channels; an ideal
    actuator's algebraic loop solved through M - d D Km)."""
    km, kc = local_gains(car)
    a_act, b_act, c_act, d_act = actuator_state_space(car)
    ns = a_act.shape[0] if car["actuator"] != "passive" else 0
    d2 = car["D"][:, :LATERAL_CHANNELS]
    km2, kc2 = km[:LATERAL_CHANNELS], kc[:LATERAL_CHANNELS]
    n = 30 + LATERAL_CHANNELS * ns
    me_inv = np.linalg.inv(car["M"] - d_act * d2 @ km2)
    # x'' = Me^-1 (-K x - (C - d D Kc) x' + D c xi + q)
    xdd = np.zeros((15, n))
    xdd[:, :15] = -me_inv @ car["K"]
    xdd[:, 15:30] = -me_inv @ (car["C"] - d_act * d2 @ kc2)
    for k in range(LATERAL_CHANNELS * (ns > 0)):
        xdd[:, 30 + k * ns:30 + (k + 1) * ns] = np.outer(me_inv @ d2[:, k], c_act)
    a = np.zeros((n, n))
    a[:15, 15:30] = np.eye(15)
    a[15:30] = xdd
    b = np.zeros((n, 15))
    b[15:30] = me_inv
    for k in range(LATERAL_CHANNELS * (ns > 0)):
        rows = slice(30 + k * ns, 30 + (k + 1) * ns)
        # xi' = a xi + b (Km x'' + Kc x')
        command = km2[k] @ xdd
        command[15:30] += kc2[k]
        a[rows] += np.outer(b_act, command)
        a[rows, rows] += a_act
        b[rows] = np.outer(b_act, km2[k] @ me_inv)
    return a, b


def responses_modal(car, w, forces):
    """x(jw) of each input kind's r (`forces`) by one eigendecomposition of the
    closed loop."""
    a, b = closed_loop(car)
    lam, v = np.linalg.eig(a)
    vinv_b = np.linalg.solve(v, b.astype(complex))
    vx = v[:15]
    resolvent = 1.0 / (1j * w[:, None] - lam[None])  # nf x n
    return [((q @ vinv_b.T) * resolvent) @ vx.T for q in forces]


def evaluate(car, method="direct"):
    """The rms metrics (docs/vehicle.md's units) of one design."""
    f = log_grid(car["grid"])
    w = 2.0 * np.pi * f
    tf = actuator_response(car, w)
    forces, feeds = track_inputs(car, w)
    if method == "direct":
        x = responses_direct(car, w, tf, forces)
    else:
        x = responses_modal(car, w, forces)
    psds = class6_temporal_psds(f, car["speed_in_s"], car["track_scale"])
    psd = sum(np.abs(outputs_of_response(car, w, tf, x[k], feeds[k]))**2 * psds[k][:, None]
              for k in range(2))
    # Mean square by the trapezoid rule in ln f: integral (f psd) d ln f.
    fpsd = f[:, None] * psd
    ms = 0.5 * ((fpsd[1:] + fpsd[:-1]) * np.diff(np.log(f))[:, None]).sum(axis=0)
    rms = np.sqrt(np.maximum(ms, 0.0))
    g = STANDARD_GRAVITY_IN_S2
    names = [("rms_front_accel_g", 1 / g), ("rms_rear_accel_g", 1 / g), ("rms_cg_accel_g", 1 / g),
             ("rms_yaw_accel_rad_s2", 1.0), ("rms_roll_accel_rad_s2", 1.0),
             ("rms_front_stroke_in", 1.0), ("rms_rear_stroke_in", 1.0),
             ("rms_front_actuator_velocity_ft_s", 1 / IN_PER_FT),
             ("rms_rear_actuator_velocity_ft_s", 1 / IN_PER_FT),
             # Two actuators per truck: the metric is one actuator's force.
             ("rms_front_actuator_force_lb", 0.5), ("rms_rear_actuator_force_lb", 0.5)]
    return {name: float(rms[i] * s) for i, (name, s) in enumerate(names)}
