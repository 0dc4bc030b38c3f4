# kite_mcap: MCAP writer/reader/recover, an OMG IDL subset parser and a generic CDR
# decoder (no DDS). Compression: zlib (CRC-32), liblz4 (frame), libzstd.
find_library(KITE_LZ4_LIB lz4)
find_library(KITE_ZSTD_LIB zstd)
find_path(KITE_LZ4_INC lz4frame.h)
find_path(KITE_ZSTD_INC zstd.h)

if(KITE_LZ4_LIB AND KITE_ZSTD_LIB AND KITE_LZ4_INC AND KITE_ZSTD_INC)
  kite_library(NAME kite_mcap
    SOURCES compression.cpp writer.cpp reader.cpp damage.cpp recover.cpp idl.cpp cdr.cpp
    DEPS ZLIB::ZLIB ${KITE_LZ4_LIB} ${KITE_ZSTD_LIB} nlohmann_json::nlohmann_json)
  target_include_directories(kite_mcap PRIVATE ${KITE_LZ4_INC} ${KITE_ZSTD_INC})

  kite_test(NAME mcap_test SOURCES test/mcap_test.cpp DEPS kite_mcap LABELS unit)
  kite_test(NAME mcap_idl_cdr_test SOURCES test/idl_cdr_test.cpp DEPS kite_mcap LABELS unit)
  kite_test(NAME mcap_writer_alloc_test SOURCES test/writer_alloc_test.cpp DEPS kite_mcap LABELS unit)
  kite_test(NAME mcap_damage_test SOURCES test/damage_test.cpp DEPS kite_mcap ZLIB::ZLIB LABELS unit)
  if(TARGET kite_msgs)
    kite_test(NAME mcap_kite_msgs_test SOURCES test/kite_msgs_cdr_test.cpp
              DEPS kite_mcap kite_msgs LABELS unit)
  endif()
else()
  message(FATAL_ERROR "kite_mcap: liblz4-dev or libzstd-dev missing (run deploy/setup.sh): the recorder, replay and every MCAP test need them")
endif()
