# core dynamics tests: test(..., suite: 'core')
