mpc:
  horizon: 30
  horizn: 31
