"""Synthetic icedem history files for the analysis tests.

write_history() writes a file that follows docs/output-format.md exactly
(every /history dataset, 1-D, chunked and extendible, with its `units`
attribute, and every root attribute); the scenario functions build the
signals of a known regime with a seeded generator, so every answer is known.
"""

import os
import sys

import h5py
import numpy as np
from scipy import signal

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
TOOLS = os.path.join(REPO, "tools")
SCRIPT = os.path.join(TOOLS, "icedem-analyze")
if TOOLS not in sys.path:
    sys.path.insert(0, TOOLS)

DT = 0.005          # s, the schema's default sample interval (200 Hz)
MASS = 1.0e5        # kg, pile mass of the compliant scenarios
RAMP = 1.0          # s, ice speed ramp
CONTACT = 1.0       # s, first ice-pile contact

UNITS = {
    "time": "s", "force_x": "N", "force_y": "N", "moment_z": "N m",
    "pile_x": "m", "pile_y": "m", "pile_rotation": "rad",
    "pile_vx": "m/s", "pile_vy": "m/s", "pile_omega": "rad/s",
    "ice_speed": "m/s", "relative_velocity": "m/s",
    "bond_failures": "1", "bond_failures_total": "1", "pile_contacts": "1",
}
INTEGER = ("bond_failures", "bond_failures_total", "pile_contacts")


def stiffness(f_n, mass=MASS):
    return mass * (2.0 * np.pi * f_n) ** 2


def write_history(path, t, force_x, pile_x, pile_vx, ice_speed, bond_failures, pile_contacts,
                  attrs=None, omit_datasets=(), omit_attrs=()):
    """Write a schema-conformant history file. relative_velocity =
    ice_speed - pile_vx and bond_failures_total = cumsum(bond_failures), as
    the schema defines them; the y/rotation channels are zero."""
    n = len(t)
    failures = np.asarray(bond_failures, dtype=np.int64).copy()
    failures[0] = 0  # schema: 0 at the first row
    data = {
        "time": np.asarray(t, float),
        "force_x": np.asarray(force_x, float),
        "force_y": np.zeros(n), "moment_z": np.zeros(n),
        "pile_x": np.asarray(pile_x, float), "pile_y": np.zeros(n), "pile_rotation": np.zeros(n),
        "pile_vx": np.asarray(pile_vx, float), "pile_vy": np.zeros(n), "pile_omega": np.zeros(n),
        "ice_speed": np.asarray(ice_speed, float),
        "relative_velocity": np.asarray(ice_speed, float) - np.asarray(pile_vx, float),
        "bond_failures": failures,
        "bond_failures_total": np.cumsum(failures),
        "pile_contacts": np.asarray(pile_contacts, dtype=np.int64),
    }
    root = {
        "icedem_version": "synthetic", "rank_count": np.int64(1),
        "config": "[case]\nname = \"synthetic\"\n", "case_name": "synthetic",
        "failure_model": "hybrid", "time_step": 1.0e-5, "sample_interval": DT,
        "ice_speed": 0.1, "ice_thickness": 0.3, "ice_compressive_strength": 2.3e6,
        "pile_diameter": 5.5, "pile_mass": MASS, "pile_stiffness": stiffness(1.0),
        "pile_damping_ratio": 0.15, "pile_natural_frequency_hz": 1.0,
        "pile_fixed": np.int64(0), "particles": np.int64(1000), "bonds": np.int64(5000),
    }
    root.update(attrs or {})
    with h5py.File(path, "w") as f:
        g = f.create_group("history")
        for name, values in data.items():
            if name in omit_datasets:
                continue
            dtype = np.int64 if name in INTEGER else np.float64
            d = g.create_dataset(name, data=values.astype(dtype), maxshape=(None,),
                                 chunks=(min(1024, max(1, n)),))
            d.attrs["units"] = UNITS[name]
        for name, value in root.items():
            if name not in omit_attrs:
                f.attrs[name] = value
    return path


def _time(duration):
    return np.arange(int(round(duration / DT)) + 1) * DT


def _ramp(t, speed):
    return speed * np.clip(t / RAMP, 0.0, 1.0)


def _poisson(rng, rate):
    return rng.poisson(np.maximum(rate, 0.0) * DT)


def intermittent_crushing(path, period=4.0, f_n=1.0, speed=0.04, loading=0.85,
                          duration=60.0, seed=1, contact=CONTACT, ringing=0.0, startup=1.0,
                          **attrs):
    """Saw-tooth load of `period` (well below f_n in frequency): for the
    first `loading` share of each cycle the pile moves with the ice
    (pile_vx = V plus 1 % noise, so relative velocity ~ 0) and the load grows
    with the displacement; then the ice fails, the load drops and the pile
    springs back. Failures burst during the drop (paper, Fig. 15). The first
    cycle starts at `contact`. `ringing`: the carried pile also rings at f_n
    with this velocity amplitude in units of V, restarted at each cycle, as
    the wind turbine's does (docs/validation.md). `startup`: the first cycle
    lasts this many periods, the ice carrying the pile as long before it
    fails, so its load peak is that many times the later ones (the fresh
    edge of a simulated sheet, docs/analysis.md section 1)."""
    rng = np.random.default_rng(seed)
    t = _time(duration)
    first = startup * period
    after = t - contact >= first
    cycle = np.where(after, period, first)                  # length of the cycle at t
    s = np.where(after, np.mod(t - contact - first, period) / period, (t - contact) / first)
    rise = speed * loading * cycle                          # displacement gained per cycle
    load_phase = s < loading
    x = np.where(load_phase, speed * s * cycle, rise * (1.0 - (s - loading) / (1.0 - loading)))
    vx = np.where(load_phase, speed + 0.01 * speed * rng.standard_normal(t.size),
                  -rise / ((1.0 - loading) * cycle))
    if ringing:
        phase = 2.0 * np.pi * f_n * s * cycle
        vx = vx + np.where(load_phase, ringing * speed * np.sin(phase), 0.0)
        x = x + np.where(load_phase, ringing * speed / (2.0 * np.pi * f_n) * (1.0 - np.cos(phase)),
                         0.0)
    return _carried_pile_history(path, rng, t, x, vx, np.where(load_phase, 20.0, 400.0),
                                 contact, speed, f_n, "icr", attrs)


def _carried_pile_history(path, rng, t, x, vx, failure_rate, contact, speed, f_n, name, attrs):
    """The saw-tooth scenarios' record: the load follows the pile
    (1e5 N + k x, noise 5 kN), the failures are Poisson at `failure_rate`
    per second, nothing before `contact`, 50 particles on the pile after."""
    k = stiffness(f_n)
    force = 1.0e5 + k * x + 5.0e3 * rng.standard_normal(t.size)
    failures = _poisson(rng, failure_rate)
    before = t < contact
    for arr in (x, vx, force, failures):
        arr[before] = 0
    contacts = np.where(before, 0, 50)
    root = {"ice_speed": speed, "pile_natural_frequency_hz": f_n, "pile_stiffness": k,
            "case_name": name}
    root.update(attrs)
    return write_history(path, t, force, x, vx, _ramp(t, speed), failures, contacts, root)


def partial_failure_cycles(path, period=15.0, f_n=0.282, speed=0.04, loading=0.85,
                           duration=80.0, contact=3.0, partial=2, keep=0.65, seed=6, **attrs):
    """Saw-tooth cycles of `period` as intermittent_crushing's (the pile
    carried by the ice while the load builds, a failure burst in each drop),
    the ice failing every period; failure number `partial` (0-based; None:
    none) is partial: the pile springs back only to `keep` of its peak
    displacement and the next cycle loads on from there, so its peak is
    1 + keep times the others. The wind turbine at the paper's element size
    does this (docs/validation.md: four failures 15.6 s apart, the second
    dropping the load by less than a whole cycle's swing)."""
    rng = np.random.default_rng(seed)
    t = _time(duration)
    x, vx, rate = np.zeros(t.size), np.zeros(t.size), np.zeros(t.size)
    base = 0.0
    for j in range(int(np.ceil((duration - contact) / period))):
        a = contact + j * period
        rising = (t >= a) & (t < a + loading * period)
        dropping = (t >= a + loading * period) & (t < a + period)
        peak = base + speed * loading * period
        end = keep * peak if j == partial else 0.0
        x[rising] = base + speed * (t[rising] - a)
        vx[rising] = speed * (1.0 + 0.01 * rng.standard_normal(int(rising.sum())))
        s = (t[dropping] - a - loading * period) / ((1.0 - loading) * period)
        x[dropping] = peak + (end - peak) * s
        vx[dropping] = (end - peak) / ((1.0 - loading) * period)
        rate[rising], rate[dropping] = 20.0, 400.0
        base = end
    return _carried_pile_history(path, rng, t, x, vx, rate, contact, speed, f_n, "icr_partial",
                                 attrs)


def cycles_with_fresh_edges(path, lengths=(13, 12, 15, 14, 40, 13, 12, 14, 15, 40, 13, 14),
                            f_n=0.282, speed=0.04, loading=0.85, contact=3.0, seed=8, **attrs):
    """Saw-tooth cycles of the given lengths (s) one after another, as
    intermittent_crushing's (the pile carried by the ice while the load
    builds, springing back to rest in a failure burst), among them long
    loadings (the 40 s ones) that carry the pile, and the load, 2.7 x as far
    as the 12-15 s cycles: the front cleared and a fresh edge loads up, as
    on the coarse 0.04 m/s record to 228.8 s (docs/validation.md). A
    normal cycle's drop is then 30-37 % of the record's load range."""
    rng = np.random.default_rng(seed)
    t = _time(contact + float(sum(lengths)) + 2.0)
    x, vx, rate = np.zeros(t.size), np.zeros(t.size), np.zeros(t.size)
    a = contact
    for length in lengths:
        rising = (t >= a) & (t < a + loading * length)
        dropping = (t >= a + loading * length) & (t < a + length)
        peak = speed * loading * length
        x[rising] = speed * (t[rising] - a)
        vx[rising] = speed * (1.0 + 0.01 * rng.standard_normal(int(rising.sum())))
        s = (t[dropping] - a - loading * length) / ((1.0 - loading) * length)
        x[dropping] = peak * (1.0 - s)
        vx[dropping] = -peak / ((1.0 - loading) * length)
        rate[rising], rate[dropping] = 20.0, 400.0
        a += length
    return _carried_pile_history(path, rng, t, x, vx, rate, contact, speed, f_n, "icr_fresh_edges",
                                 attrs)


def frequency_lock_in(path, f_n=0.7, speed=0.1, duration=60.0, seed=2, **attrs):
    """Displacement sinusoid at f_n whose velocity amplitude equals the ice
    speed, so relative_velocity = V (1 - cos) touches zero once per cycle
    (|v_rel| < 0.1 V for 14 % of it); saw-tooth load locked to the same
    frequency; failures peak at the load drop."""
    rng = np.random.default_rng(seed)
    t = _time(duration)
    k = stiffness(f_n)
    omega = 2.0 * np.pi * f_n
    amp = speed / omega
    phase = omega * (t - CONTACT)
    x = 5.0e5 / k + amp * np.sin(phase)
    vx = amp * omega * np.cos(phase) + 0.02 * speed * rng.standard_normal(t.size)
    saw = signal.sawtooth(phase, width=0.9)
    force = 5.0e5 + 2.0e5 * saw + 6.0e3 * rng.standard_normal(t.size)
    failures = _poisson(rng, 50.0 + 400.0 * (saw < -0.5))
    before = t < CONTACT
    for arr in (x, vx, force, failures):
        arr[before] = 0
    contacts = np.where(before, 0, 80)
    root = {"ice_speed": speed, "pile_natural_frequency_hz": f_n, "pile_stiffness": k,
            "case_name": "fli"}
    root.update(attrs)
    return write_history(path, t, force, x, vx, _ramp(t, speed), failures, contacts, root)


def _random_load(rng, n, mean, std, cutoff):
    """Low-pass filtered white noise (4th-order Butterworth) of given mean/std."""
    sos = signal.butter(4, cutoff, fs=1.0 / DT, output="sos")
    noise = signal.sosfilt(sos, rng.standard_normal(n + 2000))[2000:]   # drop the filter start-up
    return mean + std * noise / noise.std()


def continuous_brittle_crushing(path, f_n=1.0, speed=0.5, damping=0.15, duration=60.0,
                                seed=3, **attrs):
    """Broadband random load (white noise low-passed at 3 Hz, std 20 % of the
    mean) and the pile's response to it (m x'' + c x' + k x = F, scipy.signal.lsim):
    small random displacement; the pile never moves with the ice."""
    rng = np.random.default_rng(seed)
    t = _time(duration)
    k = stiffness(f_n)
    c = 2.0 * damping * np.sqrt(k * MASS)
    force = _random_load(rng, t.size, 2.0e5, 4.0e4, 3.0)
    force[t < CONTACT] = 0.0
    system = signal.StateSpace([[0.0, 1.0], [-k / MASS, -c / MASS]], [[0.0], [1.0 / MASS]],
                               np.eye(2), [[0.0], [0.0]])
    _, _, state = signal.lsim(system, force, t)
    x, vx = state[:, 0], state[:, 1]
    failures = _poisson(rng, np.where(t < CONTACT, 0.0, 300.0))
    contacts = np.where(t < CONTACT, 0, 100)
    root = {"ice_speed": speed, "pile_natural_frequency_hz": f_n, "pile_stiffness": k,
            "pile_damping_ratio": damping, "case_name": "cbr"}
    root.update(attrs)
    return write_history(path, t, force, x, vx, _ramp(t, speed), failures, contacts, root)


def fixed_pile(path, speed=0.2, duration=30.0, seed=4, **attrs):
    """Fixed leg (pile_fixed = 1, no motion), random crushing load."""
    rng = np.random.default_rng(seed)
    t = _time(duration)
    force = np.abs(_random_load(rng, t.size, 4.0e4, 1.5e4, 5.0))
    force[t < CONTACT] = 0.0
    zero = np.zeros(t.size)
    failures = _poisson(rng, np.where(t < CONTACT, 0.0, 200.0))
    contacts = np.where(t < CONTACT, 0, 20)
    root = {"ice_speed": speed, "pile_natural_frequency_hz": 0.0, "pile_fixed": np.int64(1),
            "pile_mass": 0.0, "pile_stiffness": 0.0, "ice_thickness": 0.18,
            "pile_diameter": 1.0, "case_name": "bohai", "failure_model": "mohr_coulomb"}
    root.update(attrs)
    return write_history(path, t, force, zero, zero, _ramp(t, speed), failures, contacts, root)


def untouched_pile(path, f_n=0.282, speed=0.2, duration=20.0, seed=5, touch=None, **attrs):
    """The ice never reaches the pile: no contact, no load, the pile at rest
    (its displacement and velocity are exactly 0, as icedem writes them).
    touch=(t0, t1): one contact of that interval with a small load, the
    pile "barely touched"."""
    rng = np.random.default_rng(seed)
    t = _time(duration)
    force = np.zeros(t.size)
    contacts = np.zeros(t.size, dtype=np.int64)
    failures = np.zeros(t.size, dtype=np.int64)
    if touch is not None:
        during = (t >= touch[0]) & (t < touch[1])
        contacts[during] = 2
        force[during] = 2.0e3 * (1.0 + 0.1 * rng.standard_normal(during.sum()))
        failures[during] = rng.poisson(1.0, during.sum())
    zero = np.zeros(t.size)
    root = {"ice_speed": speed, "pile_natural_frequency_hz": f_n, "pile_stiffness": stiffness(f_n),
            "case_name": "untouched"}
    root.update(attrs)
    return write_history(path, t, force, zero, zero, _ramp(t, speed), failures, contacts, root)


def intermittent_impacts(path, f_n=10.0, speed=0.5, duration=1.0, interval=0.08, contact_time=0.02,
                         peak=2.0e4, damping=0.05, dt=0.001, seed=6, **attrs):
    """A train of separate impacts, as in the demo case: every `interval`
    (+- 20 % jitter) the ice strikes the pile for `contact_time` with a
    half-sine load of `peak`; between the impacts the pile is free (no
    contact, no load) and rings at f_n. The pile's response by lsim; failures
    during the impacts. Sampled at `dt` (the demo writes 1 kHz)."""
    rng = np.random.default_rng(seed)
    n = int(round(duration / dt)) + 1
    t = np.arange(n) * dt
    k = stiffness(f_n)
    c = 2.0 * damping * np.sqrt(k * MASS)
    force = np.zeros(n)
    contacts = np.zeros(n, dtype=np.int64)
    start = 0.1
    while start < duration:
        during = (t >= start) & (t < start + contact_time)
        phase = (t[during] - start) / contact_time
        force[during] = peak * (0.6 + 0.4 * rng.random()) * np.sin(np.pi * phase)
        contacts[during] = rng.integers(1, 6, during.sum())
        start += interval * (0.8 + 0.4 * rng.random())
    system = signal.StateSpace([[0.0, 1.0], [-k / MASS, -c / MASS]], [[0.0], [1.0 / MASS]],
                               np.eye(2), [[0.0], [0.0]])
    _, _, state = signal.lsim(system, force, t)
    failures = rng.poisson(np.where(contacts > 0, 3.0, 0.0))
    root = {"ice_speed": speed, "pile_natural_frequency_hz": f_n, "pile_stiffness": k,
            "pile_damping_ratio": damping, "sample_interval": dt, "case_name": "impacts"}
    root.update(attrs)
    ramp = speed * np.clip(t / 0.05, 0.0, 1.0)
    return write_history(path, t, force, state[:, 0], state[:, 1], ramp, failures, contacts, root)
