<PHONEME time="0.5" textgrid="overlapping-intervals.TextGrid"/>
