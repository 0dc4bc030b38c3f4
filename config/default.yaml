# Configuration of the ground station, with the paper's values (Wood, Hesse, Smith 2017).
# Keys name their unit (_s seconds, _rad radians, _rel relative); keys without a suffix are
# dimensionless weights or counts, explained beside them.
# Every key is validated at start-up; an unknown key or a value out of range stops the
# process with exit code 2 before any DDS entity exists. Override with --set a.b=value.

timing:
  ts_s: 0.01          # T_s, control period (section 4)

mpc:                  # path-following MPC, eq. (10), section 4
  horizon: 30         # H [steps], 1..128
  q_diag: [1, 2]      # Q = diag(1, 2) on (theta, phi) deviations
  qh_scale: 5         # Q_H = 5 Q
  r: 5.0e-3           # R
  s_scale: 1.0e5      # S = 1e5 Q, soft state-bound slack
  sh_scale: 1.0e5     # S_H = 1e5 Q_H
  lm_rad: 2.5         # l_m, |gamma_cmd| <= l_m
  # Soft bounds of the line angles; the paper does not give them.
  theta_min_rad: 0.2
  theta_max_rad: 1.3
  phi_min_rad: -1.4
  phi_max_rad: 1.4

robust:               # tracking limits of the Smith predictor, section 2.2 and appendix A
  dk_rel: 0.2         # delta K = 0.2 K
  dtd_rel: 0.2        # delta t_d = 0.2 t_d
  be_rad: 0.8         # b_e, largest shifted tracking error; l_m is mpc.lm_rad
  # C0 and l_r are computed online from the identified K and t_d (section 4).
