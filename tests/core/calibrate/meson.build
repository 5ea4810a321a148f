# core calibrate tests: test(..., suite: 'core')
