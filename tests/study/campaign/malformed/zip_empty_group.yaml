# expect: 6 zip each zip group is a mapping
name: zip-empty-group
store: malformed-store/zip_empty_group.h5
zip:
  - {bo: [0, 10]}
  -
  # a comment

