# expect: YAML syntax error: unexpected ','
# at: 6:1
# A stray comma in a second document: the loop in yaml-cpp 0.7's LoadAll, after a valid first one.
name: stray
---
,
