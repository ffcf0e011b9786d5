<!-- Movements only, no voice: a surprise display from 0 s for 2 s, then a
     happiness display from 1 s for 3 s in the same emotion channel, written
     as raw muscle targets; a rounded "v"-like lip shape on the speech
     channel at 2.4 s whose funneler conflicts with the smile; a nod and a
     glance. examples/paper-figure7.xml is the same scene with speech. -->
<CONFIG tick_hz="100" random_blinks="off" idle_motion="off" auto_signals="off"/>
<MOVEMENT channel="emotion" time="0" duration="2" onset="0.3" offset="0.6"
          frontalis_medialis="1" frontalis_lateralis="1" levator_palpebrae_superioris="1" masseter="0.6"/>
<MOVEMENT channel="emotion" time="1" duration="3" onset="0.5" offset="0.8"
          zygomatic_major="1" zygomatic_minor="0.6" orbicularis_oculi_orbitalis="0.7"/>
<MOVEMENT channel="speech" time="2.4" duration="0.5" onset="0.1" offset="0.15"
          orbicularis_oris_funneler="0.9" masseter="0.2"/>
<MOVEMENT channel="head" time="0.8" duration="1.2" onset="0.4" offset="0.5" head_pitch="0.25"/>
<MOVEMENT channel="gaze" time="1.5" duration="1.5" onset="0.05" offset="0.2" eye_yaw="-0.4" eye_pitch="0.1"/>
