# Imported from the LTLMoP project customs.spec by hindsight import-ltlmop.
# Each sentence's origin and every change: the import report beside this file.
map: customs.map.yaml
sensors: [order]
actions: [grab, release]
customs: [carrying, lamp]
dialect: classic
initial: robotics
encoding: binary
kinds: lenient
---
Robot starts in dock with false
Environment starts with false
carrying is set on grab and reset on release
lamp is toggled on start of order
Do grab if and only if you are in shelf and you are not activating carrying
Do release if and only if you are in dock and you are activating carrying
If you are not activating carrying then visit shelf
If you are activating carrying then visit dock
Visit dock
