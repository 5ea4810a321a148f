# ui tests (run under Xvfb by scripts/test.sh): test(..., suite: 'ui')
