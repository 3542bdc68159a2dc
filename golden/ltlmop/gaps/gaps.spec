# Imported from the LTLMoP project gaps.spec by hindsight import-ltlmop.
# Each sentence's origin and every change: the import report beside this file.
map: gaps.map.yaml
sensors: [alarm]
actions: [beep]
customs: []
dialect: classic
initial: robotics
encoding: binary
kinds: lenient
---
Robot starts in office with false
Environment starts with false
Visit office
Visit store
Visit lab
Do beep if and only if you are sensing alarm
Always not false
