mpc:
  horizon: thirty
