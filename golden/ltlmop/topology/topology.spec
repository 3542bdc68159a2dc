# Imported from the LTLMoP project topology.spec by hindsight import-ltlmop.
# Each sentence's origin and every change: the import report beside this file.
map: topology.map.yaml
sensors: []
actions: [pick]
customs: []
dialect: classic
initial: robotics
encoding: binary
kinds: lenient
---
Robot starts in storage with false
Visit lab
Visit office
If you are in kitchen then do pick
Always not (office and pick)
