<!-- A 30-second paragraph for the speech cost figure (docs/performance.md):
     the same text as examples/paragraph.txt, spoken from 0.5 s, with a smile
     that the lip funneler and pressor keep interrupting. -->
<CONFIG tick_hz="100"/>
<PHONEME time="0.5" text="The quick brown fox jumps over the lazy dog while the farmer watches from the porch. Every morning, before the sun rises above the hills, he walks to the barn and feeds the animals. The cows wait patiently, the pigs make a terrible noise, and the old horse simply stands there, looking at him with wise brown eyes. After breakfast he repairs the fences, checks the water pumps, and sometimes drives into town to buy supplies. In the evening, when the work is done, he sits on the porch again and watches the fox, which has become something like a friend."/>
<EMOTIONDISPLAY time="0" duration="40" onset="1" offset="1" Happiness="0.6"/>
