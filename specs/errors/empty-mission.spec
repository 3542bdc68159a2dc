# A header and no sentences: the mission compiles, with a warning, and any controller realizes it.
map: ../maps/firefighting.map.yaml
---
