# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Hindsight's fixture: a pre-2012 project, old tab-separated regions and an EXPERIMENT CONFIG.

======== SETTINGS ========

Actions: # List of actions and their state (enabled = 1, disabled = 0)
light, 1

RegionFile: # Relative path of region description file
compat.regions

Sensors: # List of sensors and their state (enabled = 1, disabled = 0)
dark, 1

currentExperimentName: # Name of the experiment configuration in use
Simulated

======== EXPERIMENT CONFIG 0 ========

Calibration: # Coefficients for converting pixels to real-world coordinates (x scale, x offset, y scale, y offset)
0.02,0.0,-0.02,4.0

InitialRegion: # Initial region number
1

InitialTruths: # List of initially true propositions

Lab: # Lab configuration file
playerstage.lab

Name: # Name of the experiment
Simulated

RobotFile: # Relative path of robot description file
pioneer_stage.robot

======== SPECIFICATION ========

Spec: # Specification in structured English
Robot starts in r1 with false
Do light if and only if you are sensing dark
Visit r3
Visit r1
