// Under AddressSanitizer (MWD_SANITIZE), libfastrtps 2.9.1 itself trips the
// new-delete-type-mismatch check in RTPSReader::~RTPSReader whenever a DataReader is deleted;
// that one check is off for the tests that start participants, every other check stays on.
// Without the sanitizer this function is never called.
extern "C" const char* __asan_default_options();
extern "C" const char* __asan_default_options() {
  return "new_delete_type_mismatch=0";
}
