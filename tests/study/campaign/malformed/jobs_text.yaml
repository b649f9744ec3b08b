# expect: 4 jobs expected a number, got 'many'
name: jobs-text
store: malformed-store/jobs_text.h5
jobs: many
grid:
  bo: [0, 10]
