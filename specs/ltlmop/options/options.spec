# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Options: fast/slow, a symbolic strategy, slugs and one-hot regions; each setting's counterpart is in the report.
# The actions depend on the region the robot was in, so the fast/slow game is won as well as the plain one.

======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
grab, 1
release, 1

CompileOptions:
convexify: False
parser: structured
symbolic: True
use_region_bit_encoding: False
synthesizer: slugs
fastslow: True
decompose: True

CurrentConfigName:
basicsim

Customs: # List of custom propositions
carrying
lamp

RegionFile: # Relative path of region description file
options.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
order, 1


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts

Spec: # Specification in structured English
Robot starts in dock with false
Environment starts with false
carrying is set on grab and reset on release
lamp is toggled on start of order
Do grab if and only if you were in shelf and you are not activating carrying
Do release if and only if you were in dock and you are activating carrying
If you are not activating carrying then visit shelf
If you are activating carrying then visit dock
Visit dock
