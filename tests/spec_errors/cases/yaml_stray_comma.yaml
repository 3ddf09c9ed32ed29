# expect: YAML syntax error: unexpected ','
# at: 4:1
# A comma where the document's mapping should start: yaml-cpp 0.7's LoadAll looped for ever here.
,
