# expect: 5 jobs is a campaign key: write it at the top level
name: campaign-key-in-defaults
store: malformed-store/campaign_key_in_defaults.h5
defaults:
  jobs: 2
grid:
  bo: [0, 10]
