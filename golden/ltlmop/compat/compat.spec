# Imported from the LTLMoP project compat.spec by hindsight import-ltlmop.
# Each sentence's origin and every change: the import report beside this file.
map: compat.map.yaml
sensors: [dark]
actions: [light]
customs: []
dialect: classic
initial: robotics
encoding: binary
kinds: lenient
---
Robot starts in r1 with false
Do light if and only if you are sensing dark
Visit r3
Visit r1
