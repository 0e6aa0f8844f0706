# camimu simulate config: preset `still`: no motion at all, a fixed slightly tilted attitude.
# Gyro reads bias + noise, accel reads -R^T g + bias + noise. Nothing but the gyro bias and the
# gravity direction is observable; calibrate should refuse it (exit 3).
# All keys of configs/sim_full.yaml are accepted; omitted keys keep the preset's values.
preset: still
seed: 1
duration_s: 20
motion:
  rotation_offset_rad: [0.05, -0.03, 0.2]
  position_offset_m: [0, 0, 1.0]
