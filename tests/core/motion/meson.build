# core motion tests: test(..., suite: 'core')
