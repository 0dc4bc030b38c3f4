# A scenario overlay with three errors: all three reported, each naming this file.
mpc:
  horizon: 500
  lm_rad: 9
robust:
  be_rad: -1
