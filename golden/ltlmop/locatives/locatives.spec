# Imported from the LTLMoP project locatives.spec by hindsight import-ltlmop.
# Each sentence's origin and every change: the import report beside this file.
map: locatives.map.yaml
sensors: [mess]
actions: [vacuum]
customs: []
dialect: classic
initial: robotics
encoding: binary
kinds: lenient
---
Group Spots is living_near_kitchen, kitchen, near_kitchen_only, between_deck_and_garage_only, between_deck_and_garage_within_40_of_deck
Robot starts in (living_only or living_near_kitchen)
Visit any Spots
Visit (deck or between_deck_and_garage_within_40_of_deck or within_40_of_deck_only)
If you are sensing mess then do vacuum
If you were in (living_near_kitchen or kitchen or near_kitchen_only) then do not mess
Always not garage
