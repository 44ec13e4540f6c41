# WITS level 0 records, read back by a decoder written here from the format's definition
# (independent of the encoder).
mwd_add_unit_test(test_wits SOURCES test_wits0.cpp LIBS mwd::wits)
