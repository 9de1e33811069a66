"""How much of a force history is high-frequency noise, and at which frequencies (issue 13).

For one period k of a run's forces.h5 this prints

    noise = rms over period k of (C_L - lowpass(C_L)) / rms over period k of C_L

where lowpass is a zero-phase windowed-sinc filter with its cut-off at `--cutoff` harmonics of
the flapping/revolving frequency (default 20/T, the issue's measure), applied to the whole
history (so the period's ends are filtered with their neighbours, not wrapped). It also prints
the period means of the filtered and unfiltered series (a zero-phase low-pass filter keeps the
mean), and the strongest peaks of the spectrum of the residual C_L - lowpass(C_L) over periods
`--spectrum-from` .. k, in fine time steps, next to the acoustic times of the grid: sound
(c_s = 1/sqrt(3) lattice units per step on both levels) crossing the fine block (D), going from
the body to the nearest wall and back (2H), and crossing the box (W, the fundamental of a
standing wave between the walls has period 2 W / c_s).

    /usr/bin/python3 -m postprocess.force_noise OUT/forces.h5 [--period 3] [--series CL]
"""

import argparse
import json
import math
import sys
import tomllib

import h5py
import numpy as np

from .coefficients import load_forces
from .inputs import HelpFormatter, require_h5, run


def lowpass(signal, cutoff_per_step, transition_per_step):
    """Zero-phase low-pass: a Blackman-windowed sinc (cut-off `cutoff_per_step` cycles per
    sample, transition band about `transition_per_step` wide), applied by convolution with the
    series reflected at both ends (odd reflection about the end value, which keeps a trend
    without inventing a jump)."""
    half = int(math.ceil(2.75 / transition_per_step))  # Blackman: transition ~ 5.5 / N
    n = np.arange(-half, half + 1)
    kernel = 2.0 * cutoff_per_step * np.sinc(2.0 * cutoff_per_step * n)
    kernel *= np.blackman(len(n))
    kernel /= kernel.sum()
    pad = min(half, len(signal) - 1)
    head = 2.0 * signal[0] - signal[pad:0:-1]
    tail = 2.0 * signal[-1] - signal[-2:-pad - 2:-1]
    extended = np.concatenate([head, signal, tail])
    filtered = np.convolve(extended, kernel, mode="same")
    return filtered[pad:pad + len(signal)]


def spectrum_peaks(residual, count):
    """The `count` strongest local maxima of the amplitude spectrum of `residual` (Hann
    window), as (period in samples, amplitude)."""
    n = len(residual)
    window = np.hanning(n)
    amplitude = np.abs(np.fft.rfft((residual - residual.mean()) * window)) * 2.0 / window.sum()
    freqs = np.fft.rfftfreq(n)
    peaks = [i for i in range(2, len(amplitude) - 1)
             if amplitude[i] >= amplitude[i - 1] and amplitude[i] >= amplitude[i + 1]]
    peaks.sort(key=lambda i: -amplitude[i])
    return [(1.0 / freqs[i], amplitude[i]) for i in peaks[:count]]


def acoustic_times(path):
    """Sound crossing times of the run's grid in fine steps, from the config stored in the file."""
    with h5py.File(path, "r") as f:
        config = f.attrs.get("config")
    if config is None:
        return {}
    if isinstance(config, bytes):
        config = config.decode()
    grid = tomllib.loads(config).get("grid", {})
    L = float(grid.get("L_cells", 0))
    if L <= 0:
        return {}
    root3 = math.sqrt(3.0)
    W, D, H = (float(grid.get(k, d)) for k, d in (("domain_L", 12.0), ("fine_L", 3.0),
                                                   ("height_L", 6.0)))
    return {"fine block D": D * L * root3, "body-wall-body 2H": 2.0 * H * L * root3,
            "box W": W * L * root3, "box standing wave 2W": 2.0 * W * L * root3}


def analyse(path, period, series, cutoff, spectrum_from):
    data = load_forces(path)
    if series not in data:
        raise ValueError(f"{path}: no series {series}")
    T = data["attrs"].get("period_steps")
    if not T:
        raise ValueError(f"{path}: no period_steps attribute")
    t = data["t_over_T"]
    y = data[series]
    if t[-1] < period - 1e-9:
        raise ValueError(f"{path}: the run ends at t/T = {t[-1]:.3f}, before period {period} ends")
    steps = np.diff(data["step"]) if "step" in data else np.array([1.0])
    if np.any(steps != steps[0]):
        raise ValueError(f"{path}: forces are not written at a constant interval")
    dt_steps = float(steps[0])  # fine steps per sample
    cutoff_per_sample = cutoff / T * dt_steps
    smooth = lowpass(y, cutoff_per_sample, 0.25 * cutoff_per_sample)
    inside = (t > period - 1) & (t <= period + 1e-12)
    rms = math.sqrt(np.mean(y[inside] ** 2))
    noise = math.sqrt(np.mean((y[inside] - smooth[inside]) ** 2)) / rms
    mean_raw = float(np.mean(y[inside]))
    mean_smooth = float(np.mean(smooth[inside]))
    window = (t > min(spectrum_from, period) - 1) & (t <= period + 1e-12)
    peaks = [(p * dt_steps, a) for p, a in spectrum_peaks(y[window] - smooth[window], 6)]
    return {"file": path, "series": series, "period": period, "cutoff_harmonics": cutoff,
            "noise_over_rms": noise, "rms": rms, "mean": mean_raw, "mean_filtered": mean_smooth,
            "peaks_steps_amplitude": peaks, "acoustic_steps": acoustic_times(path),
            "period_steps": T}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=HelpFormatter)
    parser.add_argument("forces", nargs="+", help="forces.h5 of one or more runs")
    parser.add_argument("--period", type=int, default=3, help="the period k measured")
    parser.add_argument("--series", default="CL", help="the column measured (CL, CP, CT, Fy, ...)")
    parser.add_argument("--cutoff", type=float, default=20.0,
                        help="low-pass cut-off in harmonics of 1/T")
    parser.add_argument("--spectrum-from", type=int, default=2,
                        help="first period of the residual's spectrum")
    parser.add_argument("--json", action="store_true", help="one JSON object per file")
    args = parser.parse_args(argv)
    for path in args.forces:
        require_h5(path, "forces file", datasets=(args.series,))
        r = analyse(path, args.period, args.series, args.cutoff, args.spectrum_from)
        if args.json:
            print(json.dumps(r))
            continue
        print(f"{path}: {args.series} period {args.period}: noise {100 * r['noise_over_rms']:.2f} % "
              f"of rms {r['rms']:.4f} (low-pass {args.cutoff:g}/T); mean {r['mean']:.5f}, "
              f"filtered {r['mean_filtered']:.5f}")
        peaks = ", ".join(f"{p:.0f} ({a:.4f})" for p, a in r["peaks_steps_amplitude"])
        print(f"  residual peaks, period in steps (amplitude): {peaks}")
        if r["acoustic_steps"]:
            times = ", ".join(f"{k} {v:.0f}" for k, v in r["acoustic_steps"].items())
            print(f"  sound crossing times in steps: {times}")
    return 0


if __name__ == "__main__":
    sys.exit(run(main))
