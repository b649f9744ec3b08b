# expect: 6 - a campaign is one document
name: multiple-documents
store: malformed-store/multiple_documents.h5
runs: [{}]
---
name: another
runs: [{}]
