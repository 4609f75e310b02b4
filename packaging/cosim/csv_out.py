"""CSV output of a run: one row per communication step. The controller's `*_ref_active` outputs
(the reference in force) are written as `x_ref`, `y_ref`, `z_ref`, `psi_ref`."""

import numpy as np

RENAMES = {"x_ref_active": "x_ref", "y_ref_active": "y_ref", "z_ref_active": "z_ref", "psi_ref_active": "psi_ref"}
REQUIRED = [
    "time", "x", "y", "z", "theta", "phi", "psi", "x_ref", "y_ref", "z_ref", "theta_ref", "phi_ref",
    "alpha_hat_pitch", "alpha_hat_roll", "u1", "u2", "u3", "u4",
]


def write(result, path):
    names = [RENAMES.get(c, c) for c in result.columns]
    # The required columns first, in the documented order, then everything else recorded.
    order = [names.index(c) for c in REQUIRED] + [i for i, c in enumerate(names) if c not in REQUIRED]
    np.savetxt(path, result.data[:, order], delimiter=",", header=",".join(names[i] for i in order), comments="", fmt="%.17g")
    return path
