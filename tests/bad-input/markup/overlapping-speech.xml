<PHONEME time="0" phones="h:80 @:60 l:70 oU:250"/>
<PHONEME time="0.3" phones="b:70 aI:300"/>
