# db tests: test(..., suite: 'db')
