# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Hindsight's fixture: LTLMoP's firefighting mission, whose slugsin LTLMoP produced is
# ../shared/bench/slugs/firefighting.slugsin (6 regions, 2 sensors, 4 actions and customs).


======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
pick_up, 1
drop, 1
radio, 1
extinguish, 0

CompileOptions:
convexify: False
parser: structured
symbolic: False
use_region_bit_encoding: True
synthesizer: slugs
fastslow: False
decompose: False

CurrentConfigName:
basicsim

Customs: # List of custom propositions
carrying_item

RegionFile: # Relative path of region description file
firefighting.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
fire, 0
person, 1
hazardous_item, 1


======== SPECIFICATION ========

Spec: # Specification in structured English
# Initial conditions
Environment starts with false
Robot starts in porch with false

# Assumptions about the environment
If you were in porch then do not hazardous_item
If you were in porch then do not person

# Pick up hazardous items, drop them on the porch
Do pick_up if and only if you are sensing hazardous_item and you are not activating carrying_item
carrying_item is set on pick_up and reset on drop
Do drop if and only if you are in porch and you are activating carrying_item
If you were not activating carrying_item then always not porch

# Radio the people you find, and wait for them
Do radio if and only if you are sensing person
If you are activating radio or you were activating radio then stay there

# Patrol the house
If you are not activating carrying_item and you are not activating radio then visit living
If you are not activating carrying_item and you are not activating radio then visit kitchen
If you are not activating carrying_item and you are not activating radio then visit bedroom
If you are not activating carrying_item and you are not activating radio then visit hallway
If you are not activating carrying_item and you are not activating radio then visit deck
If you are activating carrying_item and you are not activating radio then visit porch
