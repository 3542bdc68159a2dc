# Imported from the LTLMoP project nonconvex.spec by hindsight import-ltlmop.
# Each sentence's origin and every change: the import report beside this file.
map: nonconvex.map.yaml
sensors: [dark]
actions: [light]
customs: []
dialect: classic
initial: robotics
encoding: binary
kinds: lenient
---
Robot starts in a with false
Do light if and only if you are sensing dark and you are in hall
Visit a
Visit b
