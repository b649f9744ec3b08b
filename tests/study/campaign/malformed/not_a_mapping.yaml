# expect: 2 - a campaign is a mapping
- name: not-a-mapping
- grid: {bo: [0, 10]}
