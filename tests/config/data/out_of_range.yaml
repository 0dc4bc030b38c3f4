mpc:
  horizon: 500
robust:
  be_rad: 0.8
