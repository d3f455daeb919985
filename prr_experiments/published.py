"""Values printed in the paper, kept in one place with their source.

Source: "Adaptive Synchronization Control of a Planar Parallel Manipulator", section IV and
Table 2 ("Simulation results"), A-S controller on the eq. 25 move, gains
``K_r = 18, K_e = 50.4, Gamma = 1.03, Lambda = 0.04`` (identity matrices). The paper does not
state its control sampling rate or integrator (MATLAB).
"""

from __future__ import annotations

TABLE_2_SOURCE = "paper, Table 2 (A-S controller, eq. 25 move, MATLAB simulation)"

#: Table 2, signed maxima of the pose error and the maximum motor torque, in the paper's units.
TABLE_2 = {
    "x_err_max_mm": -0.210,
    "y_err_max_mm": -0.083,
    "phi_err_max_deg": -0.324,
    "torque_max_Nm": 8.532,
}
