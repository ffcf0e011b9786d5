<HEAD type="nod" time="1" duration="0"/>
