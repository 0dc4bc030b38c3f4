mpc:
  horizon: 45
