# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Conflicting sentences: the robot must visit the kitchen and may never enter it
# (LTLMoP's test set marks such specs 'unreal').

======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)

CompileOptions:
convexify: False
parser: structured
symbolic: False
use_region_bit_encoding: True
synthesizer: jtlv
fastslow: False
decompose: False

CurrentConfigName:
basicsim

Customs: # List of custom propositions

RegionFile: # Relative path of region description file
conflict_unreal.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
fire, 1


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts

Spec: # Specification in structured English
Robot starts in porch
Always not kitchen
Visit kitchen
