granpack_add_test(test_contact ${CMAKE_CURRENT_SOURCE_DIR}/test_contact.cpp LIBS granpack_md)
granpack_add_test(test_contact_lanes ${CMAKE_CURRENT_SOURCE_DIR}/test_contact_lanes.cpp
                  LIBS granpack_contact)
