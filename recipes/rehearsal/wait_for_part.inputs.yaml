# The sensors of recipes/rehearsal/wait_for_part.yaml, in simulated seconds from loading:
#   lite6 sim script recipes/rehearsal/wait_for_part.inputs.yaml --target tcp://127.0.0.1:10502
- {after: 3, input: {controller: 2, value: 1}}   # the part arrives
- {after: 3, object: on}                         # and lies under the vacuum cup
