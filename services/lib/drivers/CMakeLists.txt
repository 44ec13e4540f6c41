# The sensor drivers: the ADIS16209 inclinometer on SPI and the HMC5843 magnetometer on I2C,
# with their register maps and count limits, behind the small SpiBus/I2cBus seams (bus.hpp);
# linux_bus.cpp opens the kernel's spidev and i2c-dev devices behind them.
add_library(mwd_drivers
  source/adis16209.cpp
  source/hmc5843.cpp
  source/linux_bus.cpp
)
add_library(mwd::drivers ALIAS mwd_drivers)
target_include_directories(mwd_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mwd_drivers PUBLIC mwd::core PRIVATE mwd_warnings)
