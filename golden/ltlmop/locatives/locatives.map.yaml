# Made by hindsight import-ltlmop from locatives.regions (json layout), 0.01 m per pixel, y flipped (y' = 0.01 * (400 - y))
# living = living_only, living_near_kitchen
# near_kitchen = living_near_kitchen, kitchen, near_kitchen_only
# between_deck_and_garage = between_deck_and_garage_only, between_deck_and_garage_within_40_of_deck
# within_40_of_deck = deck, between_deck_and_garage_within_40_of_deck, within_40_of_deck_only
# others = others_1, others_2, others_3
regions:
  - name: living_only
    points: [[0, 1.5], [2.5, 1.5], [2.5, 4], [0, 4]]
  - name: living_near_kitchen
    points: [[2.5, 1.5], [3, 1.5], [3, 4], [2.5, 4]]
  - name: kitchen
    points: [[3, 1.5], [6, 1.5], [6, 4], [3, 4]]
  - name: deck
    points: [[0, 0], [2, 0], [2, 1], [0, 1]]
  - name: garage
    points: [[4, 0], [6, 0], [6, 1], [4, 1]]
  - name: near_kitchen_only
    points: [[3, 1], [4, 1], [6, 1], [6, 1.5], [3, 1.5], [2.5, 1.5], [2.646447, 1.146447]]
  - name: between_deck_and_garage_only
    points: [[2.4, 0], [4, 0], [4, 1], [3, 1], [2.4, 1]]
  - name: between_deck_and_garage_within_40_of_deck
    points: [[2, 0], [2.4, 0], [2.4, 1], [2, 1]]
  - name: within_40_of_deck_only
    points: [[0, 1], [2, 1], [2.4, 1], [2.282843, 1.282843], [2, 1.4], [0, 1.4]]
  - name: others_1
    points: [[0, 1.4], [2, 1.4], [2.5, 1.5], [0, 1.5]]
  - name: others_2
    points: [[2.646447, 1.146447], [2.5, 1.5], [2, 1.4], [2.282843, 1.282843]]
  - name: others_3
    points: [[2.4, 1], [3, 1], [2.646447, 1.146447], [2.282843, 1.282843]]
