<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="p" is_default_profile="true">
    <rtps><builtin><discovery_config><leaseDuration><sec>1</sec></leaseDuration></discovery_config></builtin></rtps>
  </participant>
  <data_writer profile_name="w"><qos><reliability><kind>RELIABLE</kind></reliability></qos></data_writer>
</profiles>
