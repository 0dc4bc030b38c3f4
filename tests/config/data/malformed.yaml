mpc:
  q_diag: [1, 2
