<?xml version="1.0" encoding="UTF-8" ?>
<!-- Profiles that only the tests use: a vehicle_state writer that offers no deadline, which a
     reader with the project's vehicle_state.reader profile (deadline 50 ms) must refuse. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="test.vehicle_state.writer.no_deadline">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration><announcement_period><sec>0</sec><nanosec>100000000</nanosec></announcement_period></liveliness>
      </qos>
    </data_writer>
  </profiles>
</dds>
