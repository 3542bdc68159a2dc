# Imported from the LTLMoP project conflict_unreal.spec by hindsight import-ltlmop.
# Each sentence's origin and every change: the import report beside this file.
map: conflict_unreal.map.yaml
sensors: [fire]
actions: []
customs: []
dialect: classic
initial: robotics
encoding: binary
kinds: lenient
---
Robot starts in porch
Always not kitchen
Visit kitchen
