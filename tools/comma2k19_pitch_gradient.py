"""The suspension pitch gradient of the comma2k19 segment's car, from its
own recording (README, comma2k19 reader).

The camera is fixed to the body, and the car moves along the road, so the
angle between the camera's x axis and its own velocity, in the camera's
x-z plane, is the body's pitch on the road plus a constant mounting pitch:
`eps = atan2(u_z, u_x)`, `u` the velocity in the camera frame (x forward,
z down: `eps > 0` nose up). Its slope against the longitudinal
acceleration (`dv/dt` along the velocity, central difference over
+-`half`) and against the specific force (the same less gravity) is the
steady pitch gradient, in deg/g.

Usage: python tools/comma2k19_pitch_gradient.py [SEGMENT_DIR]
(default ../shared/data/car/comma2k19-segment). Needs numpy.
"""

import sys
from pathlib import Path

import numpy as np

G = 9.80665


def rotation(q):
    """Camera-to-ECEF rotation of the quaternion (w, x, y, z), as the reader's."""
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def main():
    seg = Path(sys.argv[1] if len(sys.argv) > 1 else "../shared/data/car/comma2k19-segment")
    pose = seg / "global_pose"
    t, p, q, v = (np.load(pose / n) for n in
                  ["frame_times", "frame_positions", "frame_orientations", "frame_velocities"])
    r = np.array([rotation(x) for x in q])
    to_cam = lambda a: np.einsum("kji,kj->ki", r, a)  # noqa: E731  (R^T a)
    u = to_cam(v)
    eps = np.arctan2(u[:, 2], u[:, 0])
    along = u / np.linalg.norm(u, axis=1)[:, None]
    up = p / np.linalg.norm(p, axis=1)[:, None]
    gravity = to_cam(-G * up)
    moving = np.linalg.norm(v, axis=1) > 5.0
    deg_per_g = np.degrees(1.0) * G
    for h in [2, 5, 10, 20]:  # +-0.1 .. +-1 s at 20 Hz
        acc = np.full_like(v, np.nan)
        acc[h:-h] = (v[2 * h:] - v[:-2 * h]) / (t[2 * h:] - t[:-2 * h])[:, None]
        a = to_cam(acc)
        ax = np.einsum("ki,ki->k", a, along)
        fx = np.einsum("ki,ki->k", a - gravity, along)
        m = moving & np.isfinite(ax)
        cols = []
        for x in (ax, fx):
            slope = np.polyfit(x[m], eps[m], 1)[0] * deg_per_g
            cols.append(f"{slope:.2f} deg/g (r {np.corrcoef(x[m], eps[m])[0, 1]:.2f})")
        print(f"window +-{h / 20:.2f} s, {m.sum()} poses: against dv/dt {cols[0]}, "
              f"against the specific force {cols[1]}")


if __name__ == "__main__":
    main()
