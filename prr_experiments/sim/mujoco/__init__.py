"""The same mechanism in MuJoCo: an independent cross-check of the model and a second plant.

Optional: needs ``mujoco`` (``pip install "prr-experiments[mujoco]"``).
"""
