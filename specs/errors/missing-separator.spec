# The line '---' between the header and the sentences is missing.
map: ../maps/firefighting.map.yaml
sensors: [person]
actions: [radio]
Robot starts in porch
Visit kitchen
