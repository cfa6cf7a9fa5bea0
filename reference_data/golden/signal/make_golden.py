"""Golden vectors for axlebox's signal module (run: python3 make_golden.py).

- bandpass_taps.csv:   scipy.signal.firwin(numtaps, [lo, hi], pass_zero=False, fs=fs)
                       (Hamming window, scaled to unit gain at the band centre)
- bandpass_output.csv: scipy.signal.convolve(x, taps, mode="same") of the input
- analytic.csv:        scipy.signal.hilbert(x) (real, imag) and |.|^2 of an
                       odd-length and an even-length input
The inputs are written too, so the Rust tests do not regenerate them.
"""
import json
import platform

import numpy as np
import scipy
from scipy import signal

rng = np.random.default_rng(20240601)

# Band-pass: 12 kHz sampling, 2.5-4 kHz band, 81 taps.
fs, lo, hi, numtaps = 12_000.0, 2_500.0, 4_000.0, 81
taps = signal.firwin(numtaps, [lo, hi], pass_zero=False, fs=fs)
n = 600
t = np.arange(n) / fs
x = (np.sin(2 * np.pi * 3_100.0 * t) + 0.7 * np.sin(2 * np.pi * 600.0 * t)
     + 0.3 * rng.standard_normal(n))
y = signal.convolve(x, taps, mode="same")
np.savetxt("bandpass_taps.csv", taps, header="tap", comments="", fmt="%.17e")
np.savetxt("bandpass_output.csv", np.column_stack([x, y]), delimiter=",",
           header="x,y", comments="", fmt="%.17e")

# Analytic signal: odd and even lengths (the Nyquist bin differs).
rows = []
for length in (255, 256):
    u = rng.standard_normal(length) + np.cos(2 * np.pi * 0.11 * np.arange(length))
    a = signal.hilbert(u)
    for v, z in zip(u, a):
        rows.append((length, v, z.real, z.imag, abs(z) ** 2))
np.savetxt("analytic.csv", np.array(rows), delimiter=",",
           header="length,x,re,im,squared_envelope", comments="", fmt="%.17e")

with open("params.json", "w") as f:
    json.dump({"bandpass": {"fs_hz": fs, "lo_hz": lo, "hi_hz": hi, "numtaps": numtaps}}, f,
              indent=2)
with open("VERSIONS.txt", "w") as f:
    f.write(f"python {platform.python_version()}\nnumpy {np.__version__}\nscipy {scipy.__version__}\n")
