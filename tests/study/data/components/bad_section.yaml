# Shaft-section component with an error on line 3 (bad_input_test: an error
# inside an included file names that file, not the study).
added_mass_per_length: 0.5 kg/m^2
shear_coefficient: 0.9
