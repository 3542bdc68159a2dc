# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Locatives: near, within D of, between, also inside a Group list.

======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
vacuum, 1

CompileOptions:
convexify: True
parser: structured
symbolic: False
use_region_bit_encoding: True
synthesizer: jtlv
fastslow: False
decompose: True

CurrentConfigName:
basicsim

Customs: # List of custom propositions

RegionFile: # Relative path of region description file
locatives.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
mess, 1


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts

Spec: # Specification in structured English
Group Spots is near kitchen, between deck and garage
Robot starts in living
Visit any Spots
Visit within 40 of deck
If you are sensing mess then do vacuum
If you were in near kitchen then do not mess
Always not garage
