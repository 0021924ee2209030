"""The time-domain car with an ideal actuator and the bump stops
(docs/vehicle-time.md) integrated by scipy.integrate.solve_ivp.

The linear part is formed here from the exporter's matrices (eqs 3.4.2-3.4.4,
the ideal actuator's algebraic loop through M - D Km):

    z = [x; x'],  z' = A z + G_q q(t) + G_b f_b(t, z),
    f_b,k = k_b (y_k - clip(y_k, -c, c)),  y_k = stroke_x[k] . x + s_k(t)

on the channels f1, f2 (the columns of D). The track, q(t) on the DOFs it
reaches and the track part s_k(t) of each stroke, is the C++ realization's
samples (at half an integrator step), read between samples by a cubic spline.
Statistics as the C++ car: rms over the output samples t_j = j dt >= warm-up,
j up to duration / dt.
"""
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

from peer_frequency import LATERAL_CHANNELS, local_gains


def linear_part(car):
    """A (30 x 30), G_q (30 x 15) and G_b (30 x 2) of the ideal-actuator loop."""
    km, kc = local_gains(car)
    d2 = car["D"][:, :LATERAL_CHANNELS]
    me_inv = np.linalg.inv(car["M"] - d2 @ km[:LATERAL_CHANNELS])
    a = np.zeros((30, 30))
    a[:15, 15:] = np.eye(15)
    a[15:, :15] = -me_inv @ car["K"]
    a[15:, 15:] = -me_inv @ (car["C"] - d2 @ kc[:LATERAL_CHANNELS])
    g_q = np.zeros((30, 15))
    g_q[15:] = me_inv
    return a, g_q, g_q @ d2


def read_track(car, path):
    """The exported samples: force per force DOF, then each truck's track
    stroke, then its rate (rows of a (signals x samples) array)."""
    n = car["track_samples"]
    signals = np.fromfile(path, dtype="<f8").reshape(-1, n)
    dofs = len(car["force_dofs"])
    return signals[:dofs], signals[dofs:dofs + 2]


class Track:
    """q(t) (15) and s(t) (2) between the samples: a cubic spline of each."""

    def __init__(self, car, forces, strokes):
        # The record is read periodically, as the C++ reads it (sample N is
        # sample 0): the run's last half step ends on it.
        signals = np.vstack([forces, strokes])
        signals = np.hstack([signals, signals[:, :1]])
        t = np.arange(signals.shape[1]) * car["track_interval_s"]
        spline = CubicSpline(t, signals.T, axis=0)
        self.coefficients = spline.c  # 4 x intervals x signals
        self.h = car["track_interval_s"]
        self.last = self.coefficients.shape[1] - 1
        self.dofs = np.asarray(car["force_dofs"])
        self.n_forces = forces.shape[0]

    def __call__(self, t):
        i = min(max(int(t / self.h), 0), self.last)
        s = t - i * self.h
        c = self.coefficients[:, i]
        v = ((c[0] * s + c[1]) * s + c[2]) * s + c[3]
        return v[:self.n_forces], v[self.n_forces:]


def simulate(car, track_path, method="Radau", rtol=1e-4, atol=1e-7):
    """Integrates the record; returns the rms strokes (in), the bump-stop
    contacts counted on the output samples, the solver's work and its CPU
    time (s, the integration alone; one thread)."""
    a, g_q, g_b = linear_part(car)
    forces, strokes = read_track(car, track_path)
    track = Track(car, forces, strokes)
    stroke_x = car["stroke_x"]
    g_q_dofs = g_q[:, track.dofs]
    k_b, c = car["bumpstop_stiffness_lbf_in"], car["bumpstop_clearance_in"]

    def stroke(t, z):
        _, s = track(t)
        return stroke_x @ z[:15] + s

    def rhs(t, z):
        q, s = track(t)
        y = stroke_x @ z[:15] + s
        return a @ z + g_q_dofs @ q + g_b @ (k_b * (y - np.clip(y, -c, c)))

    def jac(t, z):
        contact = np.abs(stroke(t, z)) > c
        j = a.copy()
        if contact.any():
            j[:, :15] += (g_b * (k_b * contact)) @ stroke_x
        return j

    samples = int(round(car["duration_s"] / car["dt_s"]))
    t_out = np.arange(samples + 1) * car["dt_s"]  # the C++ car's samples j = 0..N
    start = time.process_time()
    sol = solve_ivp(rhs, (0.0, t_out[-1]), np.zeros(30), method=method, t_eval=t_out,
                    rtol=rtol, atol=atol, jac=jac)
    cpu = time.process_time() - start
    if not sol.success:
        raise RuntimeError("solve_ivp %s failed: %s" % (method, sol.message))
    kept = t_out >= car["warmup_s"] - 1e-12
    y = np.array([stroke(t, sol.y[:, i]) for i, t in enumerate(t_out) if kept[i]])
    contact = np.abs(y) > c
    contacts = (contact[1:] & ~contact[:-1]).sum(axis=0) + contact[0]
    return {"rms_stroke_in": np.sqrt((y**2).mean(axis=0)).tolist(),
            "bumpstop_contacts": contacts.tolist(), "rhs_evaluations": int(sol.nfev),
            "jacobian_evaluations": int(sol.njev), "lu_decompositions": int(sol.nlu),
            "cpu_s": cpu}
