timing:
  ts_s: .nan
