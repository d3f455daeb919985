"""Independent plain-numpy geometry for the tests: positions only, no Jacobians.

Derivatives of these by finite differences check the closed-form maps of the model.
"""

import numpy as np


def rotation(phi):
    return np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])


def body_positions(geometry, pose, q):
    """Slider points A (3, 2), platform joints B (3, 2), link midpoints (3, 2), link angles (3,)."""
    sliders = geometry.guide_points + q[:, None] * geometry.guide_directions
    joints = pose[:2] + geometry.platform_joints @ rotation(pose[2]).T
    links = joints - sliders
    return sliders, joints, 0.5 * (sliders + joints), np.arctan2(links[:, 1], links[:, 0])
